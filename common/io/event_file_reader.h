// Reading a tfevents file back: every record's CRCs are checked and the scalar summaries returned in file order.
// Records that are not scalar summaries (file_version, or other summary kinds written by TensorFlow) are skipped.
// Pure functions; safe to call from any thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/status.h"

namespace lcerl::io {

struct ScalarEvent {
  double wall_time = 0;  // seconds since the epoch
  int64_t step = 0;
  std::string tag;
  float value = 0;
};

struct EventFileContents {
  std::string file_version;          // of the first record carrying one ("brain.Event:2")
  std::vector<ScalarEvent> scalars;  // one per summary value, in file order
  size_t records = 0;                // every record, the file_version one included
};

// Corruption "<path>: <what> at offset N" for a bad CRC, a truncated record or an undecodable Event;
// IOError if the file cannot be read.
StatusOr<EventFileContents> ReadEventFile(const std::string& path);
// The same for a whole file's bytes already in memory; source names them in errors.
StatusOr<EventFileContents> ParseEventFile(std::string_view bytes, const std::string& source);

}  // namespace lcerl::io
