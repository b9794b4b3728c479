// ServiceMetrics: the distributed service's scalars for TensorBoard and CSV, written by the coordinator for every
// role into <run_dir>/metrics/ (io::MetricsWriter: a CSV and an event file per role; docs/results-format.md):
//   coordinator  curve rows under the reference runner's tags (io::EvalScalars), per-generation statistics
//                (children's fitness per operator, f_before, DOPM rounds, archive, clusters, elites, wall time)
//                and the number of workers the coordinator counts alive
//   learner      every lcerl/status/learner sample (about 1 Hz), at the learner's counted steps
//   workers      the live workers' heartbeats (env steps/s each and summed, task delivery latency), at most one
//                batch a second, at the coordinator's counted steps
// The learner and the workers write no metrics themselves, so a run spread over hosts has all of them in one place.
// Metrics are for watching and never hold up or fail the run: a call only queues a batch (bounded: a full queue
// drops it), one background thread writes the files, and an open or write error is logged once per role and then
// only counted. Thread-safe: every method may be called from any thread (DDS callbacks included), before Open
// (batches are dropped, heartbeats kept) and after Close (dropped).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/io/metrics_writer.h"
#include "common/io/scalar.h"
#include "common/io/run_records.h"

namespace lcerl::msg {
class LearnerStatus;
class WorkerStatus;
}  // namespace lcerl::msg

namespace lcerl::coordinator {

class ServiceMetrics {
 public:
  struct Counts {
    uint64_t written = 0;  // batches in both files of their role
    uint64_t dropped = 0;  // not written: before Open, after Close, queue full, or role not open
    uint64_t errors = 0;   // failed opens and writes (the first of each role is logged)
  };

  using Clock = std::chrono::steady_clock;
  // now: the clock of the heartbeats' ages and of the once-a-second limit (tests pass their own).
  explicit ServiceMetrics(std::function<Clock::time_point()> now = Clock::now) : now_(std::move(now)) {}
  ~ServiceMetrics();  // Close()
  ServiceMetrics(const ServiceMetrics&) = delete;
  ServiceMetrics& operator=(const ServiceMetrics&) = delete;

  // Opens the three roles under run_dir and starts the writer thread; a role that cannot be opened is logged and
  // its batches dropped. A worker counts as live for `worker_lease_seconds` after its latest heartbeat (the
  // coordinator's lease). A resumed run gives the step of its checkpoint: the roles' files are cut back to it first
  // (io::CutMetricsAfterStep). Only the first call does anything.
  void Open(const std::string& run_dir, double worker_lease_seconds, int64_t resumed_at_step = -1);
  // Writes the last Workers() call if the once-a-second limit skipped it, then what is queued, and stops the writer
  // thread; the files are complete when it returns. Idempotent.
  void Close();

  // coordinator: one curve.csv row, at its counted steps.
  void Curve(const io::CurveRow& row);
  // coordinator: one generations.jsonl record, at its counted_steps_end; wall_seconds: the generation's duration.
  void Generation(const io::GenerationRecord& record, double wall_seconds);
  // learner: one status sample, at its env_steps.
  void Learner(const msg::LearnerStatus& status);
  // Keeps a worker's latest heartbeat for Workers(); writes nothing.
  void Heartbeat(const msg::WorkerStatus& status);
  // workers (and workers/alive in coordinator): the heartbeats of the workers live now, at counted_steps; at most
  // once a second (a call in between is only remembered, for Close), so the caller may call it as often as it likes.
  void Workers(int64_t counted_steps, int workers_alive);

  Counts counts() const;

  // The tags of Generation(), exposed for tests and for readers of the docs' tag table.
  static std::vector<io::Scalar> GenerationScalars(const io::GenerationRecord& record, double wall_seconds);

 private:
  enum Role { kCoordinator = 0, kLearner, kWorkers, kRoles };
  struct Batch {
    Role role;
    int64_t step;
    double wall_time;  // when it was queued, not when written
    std::vector<io::Scalar> scalars;
  };
  struct WorkerBeat {
    std::chrono::steady_clock::time_point received;
    double env_steps_per_second = 0;
    uint64_t tasks_received = 0;
    double task_latency_p50_ms = 0, task_latency_p99_ms = 0;
  };

  void Enqueue(Role role, int64_t step, std::vector<io::Scalar> scalars);
  void EnqueueLocked(Role role, int64_t step, std::vector<io::Scalar> scalars);  // under mu_; no notify
  void WriterLoop();
  void NoteError(Role role, const std::string& what);  // under mu_
  std::vector<io::Scalar> WorkerScalarsLocked(std::chrono::steady_clock::time_point now) const;

  const std::function<Clock::time_point()> now_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false, closed_ = false;
  double lease_seconds_ = 3;
  std::unique_ptr<io::MetricsWriter> writers_[kRoles];  // set by Open before the thread starts, then used by it alone
  bool error_logged_[kRoles] = {};
  std::deque<Batch> queue_;
  std::map<std::string, WorkerBeat> beats_;
  std::optional<Clock::time_point> last_workers_;
  std::optional<std::pair<int64_t, int>> skipped_;  // the latest Workers() call not written: counted steps, alive
  Counts counts_;
  std::thread writer_;
  static constexpr size_t kMaxQueued = 4096;  // batches: minutes of every role's output if the disk stalls
};

}  // namespace lcerl::coordinator
