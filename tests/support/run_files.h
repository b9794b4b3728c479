// What the multi-process tests read out of a run directory: whole files, curve.csv without its wall-clock column
// (the only one that may differ between two runs of the same config), and fresh temporary directories.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lcerl::testing {

// The whole file; empty if it cannot be read.
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// curve.csv with its third column (wall_seconds) left out of every line; empty trailing cells kept.
inline std::string CurveWithoutWallTime(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    for (size_t i = 0; i < cells.size(); ++i)
      if (i != 2) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

// An integer field of a flat JSON object (service.json, output.json); -1 if missing.
inline int64_t JsonInt(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::stoll(json.substr(at + key.size() + 3));
}

// <tmp>/lcerl-<suite>-<name>-<pid>, emptied and created.
inline std::string FreshTempDir(const std::string& suite, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("lcerl-" + suite + "-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace lcerl::testing
