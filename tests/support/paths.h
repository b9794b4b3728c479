// Where a test finds the project's binaries and source files. Compiled in by lcerl_add_test; the environment
// variables LCERL_BIN_DIR and LCERL_SOURCE_DIR override them (e.g. to test an installed build).
#pragma once

#include <cstdlib>
#include <string>

namespace lcerl::testing {

inline std::string BinPath(const std::string& name) {
  const char* dir = std::getenv("LCERL_BIN_DIR");
  return std::string(dir ? dir : LCERL_TEST_BIN_DIR) + "/" + name;
}

inline std::string SourcePath(const std::string& relative) {
  const char* dir = std::getenv("LCERL_SOURCE_DIR");
  return std::string(dir ? dir : LCERL_TEST_SOURCE_DIR) + "/" + relative;
}

}  // namespace lcerl::testing
