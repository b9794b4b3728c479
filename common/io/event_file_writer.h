// EventFileWriter: appends scalar summaries to one TensorBoard event file,
//   <dir>/events.out.tfevents.<unix seconds>.<hostname>
// whose first record is the Event{file_version: "brain.Event:2"} TensorBoard looks for. Every WriteScalars call
// is one Event and is flushed to the OS before returning, so a live `tensorboard --logdir` sees it.
// Never overwrites: if the name is taken (two writers in one second), ".1", ".2", ... is appended.
// Not thread-safe: callers serialize (MetricsWriter does).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/io/scalar.h"
#include "common/util/status.h"

namespace lcerl::io {

constexpr const char* kEventFileVersion = "brain.Event:2";

class EventFileWriter {
 public:
  // Creates dir (and parents) if needed and a new event file in it. wall_time: seconds since the epoch, for
  // the file's name and first record (tests pass a fixed one; < 0 means now).
  static StatusOr<std::unique_ptr<EventFileWriter>> Create(const std::string& dir, double wall_time = -1);
  ~EventFileWriter();
  EventFileWriter(const EventFileWriter&) = delete;
  EventFileWriter& operator=(const EventFileWriter&) = delete;

  // One Event at (step, wall_time) holding every scalar of the batch; flushed. IOError names the file.
  Status WriteScalars(int64_t step, double wall_time, const std::vector<Scalar>& scalars);

  const std::string& path() const { return path_; }

 private:
  EventFileWriter(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  Status Append(const std::string& serialized_event);

  std::string path_;
  std::FILE* file_;
};

// Seconds since the Unix epoch, the clock of wall_time fields.
double UnixSeconds();

}  // namespace lcerl::io
