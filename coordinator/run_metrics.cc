#include "coordinator/run_metrics.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "common/dds/message_types.h"
#include "common/io/eval_scalars.h"
#include "common/io/event_file_writer.h"

namespace lcerl::coordinator {
namespace {

constexpr const char* kRoleNames[] = {"coordinator", "learner", "workers"};

// Worker ids are <host>-<pid>; a host name with a character MetricsWriter refuses (or a '/', which would nest
// TensorBoard's groups) must not cost the worker its charts.
std::string TagPart(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s.empty() ? "_" : s;
}

}  // namespace

ServiceMetrics::~ServiceMetrics() { Close(); }

void ServiceMetrics::Open(const std::string& run_dir, double worker_lease_seconds, int64_t resumed_at_step) {
  std::lock_guard<std::mutex> lock(mu_);
  if (open_ || closed_) return;
  lease_seconds_ = worker_lease_seconds;
  for (int r = 0; r < kRoles; ++r) {
    if (resumed_at_step >= 0)
      if (Status s = io::CutMetricsAfterStep(run_dir, kRoleNames[r], resumed_at_step); !s.ok())
        NoteError(static_cast<Role>(r), s.ToString());
    auto w = io::MetricsWriter::Open(run_dir, kRoleNames[r]);
    if (w.ok()) {
      writers_[r] = std::move(*w);
    } else {
      NoteError(static_cast<Role>(r), w.status().ToString());
    }
  }
  open_ = true;
  writer_ = std::thread([this] { WriterLoop(); });
}

void ServiceMetrics::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) return;
    // The run's last state (at the budget, typically) is written even when the once-a-second limit skipped it.
    if (skipped_) {
      EnqueueLocked(kCoordinator, skipped_->first, {{"workers/alive", static_cast<double>(skipped_->second)}});
      EnqueueLocked(kWorkers, skipped_->first, WorkerScalarsLocked(now_()));
      skipped_.reset();
    }
    closed_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& w : writers_) w.reset();
  // Errors were logged as they came (once per role); this is the summary.
  spdlog::info("metrics: {} batches written, {} dropped, {} errors", counts_.written, counts_.dropped, counts_.errors);
}

ServiceMetrics::Counts ServiceMetrics::counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counts_;
}

void ServiceMetrics::NoteError(Role role, const std::string& what) {
  ++counts_.errors;
  if (error_logged_[role]) return;
  error_logged_[role] = true;
  spdlog::warn("metrics/{}: {} (the run goes on; later errors of this role are only counted)", kRoleNames[role],
               what);
}

void ServiceMetrics::Enqueue(Role role, int64_t step, std::vector<io::Scalar> scalars) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    EnqueueLocked(role, step, std::move(scalars));
  }
  cv_.notify_all();
}

void ServiceMetrics::EnqueueLocked(Role role, int64_t step, std::vector<io::Scalar> scalars) {
  if (!open_ || closed_ || !writers_[role] || queue_.size() >= kMaxQueued) {
    ++counts_.dropped;
    return;
  }
  queue_.push_back({role, step, io::UnixSeconds(), std::move(scalars)});
}

void ServiceMetrics::WriterLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return closed_ || !queue_.empty(); });
    if (queue_.empty()) return;  // closed and drained
    std::deque<Batch> batches;
    batches.swap(queue_);
    lock.unlock();
    // The files are written outside mu_, so callers queueing batches never wait for the disk.
    std::vector<std::pair<Role, Status>> failures;
    for (const Batch& b : batches) {
      Status s = writers_[b.role]->Write(b.step, b.wall_time, b.scalars);
      if (!s.ok()) failures.emplace_back(b.role, std::move(s));
    }
    lock.lock();
    counts_.written += batches.size() - failures.size();
    for (const auto& [role, s] : failures) NoteError(role, s.ToString());
  }
}

void ServiceMetrics::Curve(const io::CurveRow& row) {
  const io::EvalPoint point{row.rl_return_mean,
                            row.rl_return_std,
                            row.has_best_archive ? row.best_archive_return_mean : NAN,
                            row.has_best_archive ? row.best_archive_return_std : NAN,
                            row.total_env_steps,
                            row.wall_seconds};
  Enqueue(kCoordinator, row.counted_steps, io::EvalScalars(point));
}

std::vector<io::Scalar> ServiceMetrics::GenerationScalars(const io::GenerationRecord& record, double wall_seconds) {
  std::vector<io::Scalar> s = {{"generation/index", static_cast<double>(record.generation)},
                               {"generation/f_before", record.f_before},
                               {"generation/wall_seconds", wall_seconds}};
  // Children per operator, in the order the operators first appear (proximal/DOPM children are the even ones).
  std::vector<std::string> ops;
  for (const io::ChildRecord& c : record.children)
    if (std::find(ops.begin(), ops.end(), c.op) == ops.end()) ops.push_back(c.op);
  for (const std::string& op : ops) {
    double sum = 0, best = -INFINITY;
    int n = 0;
    for (const io::ChildRecord& c : record.children)
      if (c.op == op) sum += c.fitness, best = std::max(best, c.fitness), ++n;
    s.push_back({"children/" + op + "_fitness_mean", sum / n});
    s.push_back({"children/" + op + "_fitness_max", best});
  }
  int mutated = 0, rounds = 0, second = 0;
  for (const io::ChildRecord& c : record.children) {
    if (!c.mutated) continue;
    ++mutated;
    rounds += static_cast<int>(c.rounds.size());
    second += c.rounds.size() > 1 ? 1 : 0;
  }
  if (mutated > 0) {
    s.push_back({"mutation/rounds_mean", static_cast<double>(rounds) / mutated});
    s.push_back({"mutation/second_round_share", static_cast<double>(second) / mutated});
  }
  s.push_back({"archive/size", static_cast<double>(record.archive.size())});
  if (!record.archive.empty()) {
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (const io::ArchiveRecord& a : record.archive)
      lo = std::min(lo, a.fitness), hi = std::max(hi, a.fitness), sum += a.fitness;
    s.push_back({"archive/fitness_min", lo});
    s.push_back({"archive/fitness_mean", sum / static_cast<double>(record.archive.size())});
    s.push_back({"archive/fitness_max", hi});
  }
  if (!record.assignment.empty()) {
    // K-means labels are arbitrary from one generation to the next, so per-label charts would mean nothing:
    // the spread of the sizes does (a single dominant cluster means the diversity selection has little to do).
    std::map<int, int> sizes;
    for (int k : record.assignment) ++sizes[k];
    int lo = static_cast<int>(record.assignment.size()), hi = 0;
    for (const auto& [k, n] : sizes) lo = std::min(lo, n), hi = std::max(hi, n);
    s.push_back({"clusters/count", static_cast<double>(sizes.size())});
    s.push_back({"clusters/min_size", static_cast<double>(lo)});
    s.push_back({"clusters/max_size", static_cast<double>(hi)});
  }
  s.push_back({"elites/count", static_cast<double>(record.elites.size())});
  if (!record.elite_returns.empty()) {
    double sum = 0, best = -INFINITY;
    for (double r : record.elite_returns) sum += r, best = std::max(best, r);
    s.push_back({"elites/return_mean", sum / static_cast<double>(record.elite_returns.size())});
    s.push_back({"elites/return_max", best});
  }
  return s;
}

void ServiceMetrics::Generation(const io::GenerationRecord& record, double wall_seconds) {
  Enqueue(kCoordinator, record.counted_steps_end, GenerationScalars(record, wall_seconds));
}

void ServiceMetrics::Learner(const msg::LearnerStatus& m) {
  std::vector<io::Scalar> s = {{"learner/updates", static_cast<double>(m.updates())},
                               {"learner/updates_per_s", m.updates_per_second()},
                               {"learner/buffer_size", static_cast<double>(m.buffer_size())},
                               {"learner/busy_fraction", m.busy_fraction()},
                               {"learner/transitions_rejected", static_cast<double>(m.transitions_rejected())},
                               {"learner/actor_version", static_cast<double>(m.actor_version())}};
  // Before the first update the losses are the trainer's initial zeros, not measurements: left out.
  if (m.updates() > 0) {
    s.push_back({io::kCriticLossTag, m.critic_loss()});
    s.push_back({io::kMeanQTag, m.mean_q()});
    s.push_back({"learner/actor_loss", m.actor_loss()});
  }
  Enqueue(kLearner, static_cast<int64_t>(m.env_steps()), std::move(s));
}

void ServiceMetrics::Heartbeat(const msg::WorkerStatus& m) {
  std::lock_guard<std::mutex> lock(mu_);
  WorkerBeat& b = beats_[m.worker_id()];
  b.received = now_();
  b.env_steps_per_second = m.env_steps_per_second();
  b.tasks_received = m.tasks_received();
  b.task_latency_p50_ms = m.task_latency_p50_ms();
  b.task_latency_p99_ms = m.task_latency_p99_ms();
}

std::vector<io::Scalar> ServiceMetrics::WorkerScalarsLocked(std::chrono::steady_clock::time_point now) const {
  std::vector<io::Scalar> s;
  const auto lease = std::chrono::duration<double>(lease_seconds_);
  double sum = 0, worst_p50 = 0, worst_p99 = 0;
  for (const auto& [id, b] : beats_) {
    if (now - b.received >= lease) continue;  // silent: dead to the coordinator too
    const std::string tag = "workers/" + TagPart(id) + "/";
    s.push_back({tag + "env_steps_per_s", b.env_steps_per_second});
    sum += b.env_steps_per_second;
    if (b.tasks_received > 0) {  // no latency before the first task
      s.push_back({tag + "task_latency_p50_ms", b.task_latency_p50_ms});
      s.push_back({tag + "task_latency_p99_ms", b.task_latency_p99_ms});
      worst_p50 = std::max(worst_p50, b.task_latency_p50_ms);
      worst_p99 = std::max(worst_p99, b.task_latency_p99_ms);
    }
  }
  s.push_back({"workers/env_steps_per_s", sum});
  // Percentiles of different workers do not combine; the worst worker's is what shows a delivery problem.
  s.push_back({"workers/worst_task_latency_p50_ms", worst_p50});
  s.push_back({"workers/worst_task_latency_p99_ms", worst_p99});
  return s;
}

void ServiceMetrics::Workers(int64_t counted_steps, int workers_alive) {
  std::vector<io::Scalar> s;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = now_();
    if (last_workers_ && now - *last_workers_ < std::chrono::seconds(1)) {
      skipped_ = {counted_steps, workers_alive};  // Close writes it if nothing comes after
      return;
    }
    last_workers_ = now;
    skipped_.reset();
    s = WorkerScalarsLocked(now);
  }
  Enqueue(kCoordinator, counted_steps, {{"workers/alive", static_cast<double>(workers_alive)}});
  Enqueue(kWorkers, counted_steps, std::move(s));
}

}  // namespace lcerl::coordinator
