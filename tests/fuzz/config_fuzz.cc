// Fuzz target: the text config and --set overrides (common/config). Input: config text, then optionally a line
// "--set" and one override per line. A config that passes the checks must print as text that reads back to a
// config that passes them too and prints the same.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/config.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using lcerl::config::RunConfig;

std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines;
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    lines.emplace_back(text.substr(0, nl));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSetMarker = "\n--set\n";
  const size_t marker = input.find(kSetMarker);
  const std::string text(input.substr(0, marker));
  RunConfig config;
  if (!lcerl::config::ParseRunConfigText(text, "fuzz.pbtxt", &config).ok()) return 0;
  if (marker != std::string_view::npos)
    for (const std::string& assignment : Lines(input.substr(marker + kSetMarker.size())))
      if (!lcerl::config::ApplyOverride(assignment, &config).ok()) return 0;
  // Fields that name files are the file system's business, not the parser's: a fuzzer must not read /dev/zero.
  config.mutable_task()->mutable_memg()->clear_data_csv();
  config.mutable_dds()->clear_xml_profile();
  if (!lcerl::config::ValidateRunConfig(config, "fuzz.pbtxt").ok()) return 0;

  const std::string printed = lcerl::config::EffectiveConfigText(config);
  RunConfig reread;
  FUZZ_CHECK(lcerl::config::ParseRunConfigText(printed, "printed", &reread).ok());
  FUZZ_CHECK(lcerl::config::ValidateRunConfig(reread, "printed").ok());
  FUZZ_CHECK(lcerl::config::EffectiveConfigText(reread) == printed);
  FUZZ_CHECK(lcerl::config::EffectiveRunId(reread) == lcerl::config::EffectiveRunId(config));
  return 0;
}
