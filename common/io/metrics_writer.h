// MetricsWriter: the scalar metrics sink of every role. Each batch goes to two files under a run directory,
//   <run_dir>/metrics/<role>.csv                              wall_time,step,tag,value (header on first write)
//   <run_dir>/metrics/<role>/events.out.tfevents.<secs>.<host>  one Event per batch (event_file_writer.h)
// One event directory per role because TensorBoard, by default, follows only the newest event file of a
// directory. The CSV is long (one row per scalar) because roles write batches of different tags at different
// rates; numbers are %.17g so they read back exactly. Both files are flushed after every batch, and the CSV is
// appended to if it exists (a resumed run continues it).
// Thread-safe: Write may be called from any thread.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/io/event_file_writer.h"
#include "common/io/scalar.h"
#include "common/util/status.h"

namespace lcerl::io {

// What a resumed run does before Open: cuts <role>.csv and every event file of the role back to the rows and
// events of steps <= step (all that the checkpoint it resumes from had seen), so that the steps between that
// checkpoint and the crash are not there twice. A damaged end (the crash cut a line or a record) goes too. Each
// file is rewritten atomically; missing files are no error (nothing was written yet).
Status CutMetricsAfterStep(const std::string& run_dir, const std::string& role, int64_t step);

// One row of <role>.csv, as MetricsWriter writes it.
struct MetricRow {
  double wall_time = 0;
  int64_t step = 0;
  std::string tag;
  double value = 0;
};
// The rows of a metrics CSV (the header first). InvalidArgument naming path and line for a row that is not
// wall_time,step,tag,value with numbers where numbers go ("nan" and "inf" are numbers: a diverged update's loss).
// A last line without its newline (a run still writing it, or cut by a crash) is left out.
StatusOr<std::vector<MetricRow>> ParseMetricsCsv(const std::string& text, const std::string& path);

class MetricsWriter {
 public:
  // role names the files: "learner", "coordinator", "worker-3", "reference", ...
  static StatusOr<std::unique_ptr<MetricsWriter>> Open(const std::string& run_dir, const std::string& role);
  ~MetricsWriter();
  MetricsWriter(const MetricsWriter&) = delete;
  MetricsWriter& operator=(const MetricsWriter&) = delete;

  // Tags must be non-empty and free of ',', '"' and line breaks (InvalidArgument), so the CSV needs no quoting.
  Status Write(int64_t step, const std::vector<Scalar>& scalars);  // wall time now
  Status Write(int64_t step, double wall_time, const std::vector<Scalar>& scalars);

  const std::string& csv_path() const { return csv_path_; }
  const std::string& event_path() const { return events_->path(); }

 private:
  MetricsWriter(std::string csv_path, std::FILE* csv, std::unique_ptr<EventFileWriter> events)
      : csv_path_(std::move(csv_path)), csv_(csv), events_(std::move(events)) {}

  std::mutex mu_;
  const std::string csv_path_;
  std::FILE* const csv_;
  const std::unique_ptr<EventFileWriter> events_;
};

}  // namespace lcerl::io
