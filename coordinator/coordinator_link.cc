#include "coordinator/coordinator_link.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/dds/open_endpoint.h"
#include "common/dds/vocabulary.h"
#include "common/util/long_wait.h"
#include "coordinator/run_metrics.h"
#include "coordinator/service_report.h"

namespace lcerl::coordinator {

StatusOr<std::unique_ptr<CoordinatorLink>> CoordinatorLink::Create(dds::RoleProcess& role,
                                                                   const TaskScheduler::Options& scheduling,
                                                                   ServiceMetrics* metrics) {
  std::unique_ptr<CoordinatorLink> link(new CoordinatorLink(role, scheduling, metrics));
  if (Status s = link->CreateEndpoints(); !s.ok()) return s;
  return link;
}

CoordinatorLink::CoordinatorLink(dds::RoleProcess& role, const TaskScheduler::Options& scheduling,
                                 ServiceMetrics* metrics)
    : role_(role),
      metrics_(metrics),
      lease_seconds_(scheduling.lease_seconds),
      limits_(AnswerLimitsOf(role.config())),
      scheduler_(scheduling) {}

// The readers go first: their callbacks use the maps and the scheduler, which outlive them.
CoordinatorLink::~CoordinatorLink() {
  results_reader_.reset();
  replies_reader_.reset();
  actors_reader_.reset();
  weights_reader_.reset();
  reports_reader_.reset();
  workers_reader_.reset();
  learner_status_reader_.reset();
}

Status CoordinatorLink::CreateEndpoints() {
  auto& part = role_.participant();
  const std::string& run = role_.run_id();
  auto writer = [&part](auto& member, dds::TopicId topic) { return dds::OpenWriter(part, topic, &member); };
  // Every callback records the sample under mu_ and wakes Await().
  auto reader = [&part, &run, this](auto& member, dds::TopicId topic, auto on_sample) {
    return dds::OpenReader(part, topic, run, [this, on_sample](const auto& m) {
      std::lock_guard<std::mutex> lock(mu_);
      on_sample(m);
      ++arrivals_;
      arrived_.notify_all();
    }, &member);
  };
  for (Status s : {writer(tasks_, dds::TopicId::kTasks), writer(state_requests_, dds::TopicId::kStateRequests),
                   writer(sgd_requests_, dds::TopicId::kSgdRequests),
                   writer(commands_, dds::TopicId::kLearnerCommands),
                   writer(status_, dds::TopicId::kCoordinatorStatus), writer(control_, dds::TopicId::kControl)})
    if (!s.ok()) return s;
  for (Status s : {
           reader(results_reader_, dds::TopicId::kTaskResults, [this](const msg::TaskResult& m) { OnResult(m); }),
           reader(replies_reader_, dds::TopicId::kStateReplies,
                  [this](const msg::StateSampleReply& m) { OnReply(m); }),
           reader(actors_reader_, dds::TopicId::kActors,
                  [this](const msg::ActorWeights& m) {
                    if (m.request_id() != 0) OnSgdChild(m);  // an SGD child; the others are the workers'
                  }),
           reader(weights_reader_, dds::TopicId::kWeights,
                  [this](const msg::ActorWeights& m) {
                    weights_latency_.Add(MillisecondsSince(m.publish_time_ns()));
                    weights_ = m;
                  }),
           reader(reports_reader_, dds::TopicId::kLearnerReports,
                  [this](const msg::LearnerReport& m) { OnReport(m); }),
           reader(workers_reader_, dds::TopicId::kWorkerStatus,
                  [this](const msg::WorkerStatus& m) { OnHeartbeat(m); }),
           reader(learner_status_reader_, dds::TopicId::kLearnerStatus,
                  [this](const msg::LearnerStatus& m) { metrics_->Learner(m); }),
       })
    if (!s.ok()) return s;
  return Status::OK();
}

void CoordinatorLink::DropForeign(const char* topic, uint64_t id, const std::string& why) {
  ++foreign_samples_;
  // A stream of them (a process writing under our run id) is told of in the first few and then every 1000th.
  if (foreign_samples_ <= 5 || foreign_samples_ % 1000 == 0)
    spdlog::warn("{} {} under this run's id dropped ({} so far): {}", topic, id, foreign_samples_, why);
}

void CoordinatorLink::OnReport(const msg::LearnerReport& m) {
  if (m.command_id() == 0) {
    const bool running_async = std::any_of(commands_sent_.begin(), commands_sent_.end(), [](const auto& sent) {
      return sent.second.kind() == dds::learner_command::kRunAsync;
    });
    if (!running_async) return DropForeign("progress report", 0, "no RUN_ASYNC command is running");
    if (std::string why = ProgressMismatch(m, learner_counted_, limits_); !why.empty())
      return DropForeign("progress report", 0, why);
    learner_counted_ = m.counted_steps();
    return OnProgress(m);
  }
  auto sent = commands_sent_.find(m.command_id());
  if (sent == commands_sent_.end()) return DropForeign("learner report", m.command_id(), "answers no command sent");
  if (reports_.count(m.command_id()) > 0)
    return DropForeign("learner report", m.command_id(), "the command's report already arrived");
  if (std::string why = ReportMismatch(sent->second, m, learner_counted_, limits_); !why.empty())
    return DropForeign("learner report", m.command_id(), why);
  learner_counted_ = m.counted_steps();
  reports_[m.command_id()] = m;
}

void CoordinatorLink::OnReply(const msg::StateSampleReply& m) {
  auto sent = state_requests_sent_.find(m.request_id());
  if (sent == state_requests_sent_.end() || replies_.count(m.request_id()) > 0)
    return DropForeign("state reply", m.request_id(), "answers no open request");
  if (std::string why = ReplyMismatch(sent->second.first, sent->second.second, m); !why.empty())
    return DropForeign("state reply", m.request_id(), why);
  replies_[m.request_id()] = m;
}

void CoordinatorLink::OnSgdChild(const msg::ActorWeights& m) {
  auto sent = sgd_requests_sent_.find(m.request_id());
  if (sent == sgd_requests_sent_.end() || sgd_children_.count(m.request_id()) > 0)
    return DropForeign("SGD child", m.request_id(), "answers no open request");
  const std::vector<uint32_t> shape = weights_ ? weights_->layer_sizes() : std::vector<uint32_t>{};
  if (std::string why = SgdChildMismatch(sent->second, shape, m); !why.empty())
    return DropForeign("SGD child", m.request_id(), why);
  sgd_children_[m.request_id()] = m;
}

void CoordinatorLink::OnResult(const msg::TaskResult& m) {
  // Not ours, a re-issued task's second answer, or from a worker the task never went to (counted by the scheduler).
  if (!scheduler_.OnResult(m.task_id(), m.worker_id(), Clock::now())) return;
  if (!m.ok() && failure_.empty())
    failure_ = "task " + std::to_string(m.task_id()) + " failed on " + m.worker_id() + ": " + m.error();
  tasks_in_flight_[m.task_id()].result = m;
}

void CoordinatorLink::OnProgress(const msg::LearnerReport& m) {
  for (size_t i = 0; i < m.eval_steps().size(); ++i) {
    progress_.eval_steps().push_back(m.eval_steps()[i]);
    progress_.eval_return_mean().push_back(m.eval_return_mean()[i]);
    progress_.eval_return_std().push_back(m.eval_return_std()[i]);
    progress_.eval_counted_steps().push_back(m.eval_counted_steps()[i]);
  }
  for (size_t i = 0; i < m.completed_task_ids().size(); ++i) {
    progress_.completed_task_ids().push_back(m.completed_task_ids()[i]);
    progress_.completed_task_steps().push_back(m.completed_task_steps()[i]);
  }
  progress_.counted_steps(std::max(progress_.counted_steps(), m.counted_steps()));
  progress_.duplicates_dropped(m.duplicates_dropped());
  progress_arrived_ = true;
}

void CoordinatorLink::OnHeartbeat(const msg::WorkerStatus& m) {
  const auto beat = scheduler_.OnHeartbeat({m.worker_id(), m.tasks_running(), m.tasks_done(), m.transition_readers()},
                                          Clock::now());
  if (beat.joined) spdlog::info("worker {} on {} joined", m.worker_id(), m.host());
  if (beat.lost_learner)
    spdlog::warn("worker {} on {}: its writer of lcerl/transitions lost every reader, so its elite episodes "
                 "cannot reach the learner; it takes no new task until it has one{}", m.worker_id(), m.host(),
                 role_.UnmatchedPeerHint());
  if (beat.found_learner) spdlog::info("worker {} reaches the learner: it takes tasks", m.worker_id());
  worker_status_[m.worker_id()] = m;
  metrics_->Heartbeat(m);
  if (beat.requeued > 0) {
    spdlog::warn("worker {} never received {} task(s): re-issued", m.worker_id(), beat.requeued);
    DispatchLocked();
  }
}

void CoordinatorLink::DispatchLocked() {
  if (role_.paused()) return;  // queued tasks wait for RESUME
  // A worker takes tasks once our task writer has matched every live worker's reader (volatile topic: a task
  // written before the match would be lost).
  for (const TaskScheduler::Assignment& a : scheduler_.Dispatch(tasks_->matched_readers(), Clock::now())) {
    auto in_flight = tasks_in_flight_.find(a.task);
    if (in_flight == tasks_in_flight_.end()) continue;  // its result was taken meanwhile
    msg::Task& task = in_flight->second.task;
    task.worker_id(a.worker);
    task.publish_time_ns(RealtimeNs());
    WriteRetrying(*tasks_, task);
  }
}

Status CoordinatorLink::Await(const std::function<bool()>& done, const std::string& waiting_for) {
  LongWait wait(role_.config().service().wait_warning_seconds());
  for (;;) {
    uint64_t seen = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!failure_.empty()) return Status::Internal(failure_);
      seen = arrivals_;
    }
    if (done()) return Status::OK();
    if (role_.stop_requested()) return Status::Unavailable("stopped");
    {
      std::unique_lock<std::mutex> lock(mu_);
      for (const TaskScheduler::WorkerLoss& lost : scheduler_.ExpireLeases(Clock::now()))
        spdlog::warn("worker {} silent for {:.1f} s: dead; {} task(s) re-issued", lost.worker, lease_seconds_,
                     lost.requeued);
      for (const TaskScheduler::WorkerLoss& late : scheduler_.ExpireTasks(Clock::now()))
        spdlog::warn("worker {} did not answer {} task(s) in {:.0f} s: re-issued, and it takes no new task for a "
                     "while", late.worker, late.requeued, role_.config().service().task_timeout_seconds());
      DispatchLocked();
      // Whatever arrived since done() was tried is seen at once: only an unchanged count sleeps.
      arrived_.wait_for(lock, std::chrono::milliseconds(50), [&] { return arrivals_ != seen; });
    }
    if (on_idle_) on_idle_();
    if (role_.paused()) {
      wait.Restart();  // the time held is not waiting
    } else if (!waiting_for.empty()) {
      wait.Tick([&] { return waiting_for + role_.UnmatchedPeerHint(); });
    }
  }
}

void CoordinatorLink::Fail(const std::string& message) {
  std::lock_guard<std::mutex> lock(mu_);
  if (failure_.empty()) failure_ = message;
  ++arrivals_;
  arrived_.notify_all();
}

std::string CoordinatorLink::PeersMissing() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string missing;
  auto need = [&](bool present, const std::string& what) {
    if (!present) missing += (missing.empty() ? "" : ", ") + what;
  };
  auto reader_of = [](const auto& writer) { return "the learner's reader of " + std::string(writer->info().name); };
  auto writer_of = [](const auto& reader) { return "the learner's writer of " + std::string(reader->info().name); };
  need(commands_->matched_readers() > 0, reader_of(commands_));
  need(state_requests_->matched_readers() > 0, reader_of(state_requests_));
  need(sgd_requests_->matched_readers() > 0, reader_of(sgd_requests_));
  need(reports_reader_->matched_writers() > 0, writer_of(reports_reader_));
  need(replies_reader_->matched_writers() > 0, writer_of(replies_reader_));
  need(actors_reader_->matched_writers() > 0, writer_of(actors_reader_));
  need(weights_.has_value(), "the learner's first actor on lcerl/weights");
  need(scheduler_.has_workers(), "a worker's heartbeat on lcerl/status/worker");
  return missing;
}

void CoordinatorLink::Submit(msg::Task task) {
  std::lock_guard<std::mutex> lock(mu_);
  const uint64_t id = task.task_id();
  tasks_in_flight_[id].task = std::move(task);
  scheduler_.Submit(id);
  DispatchLocked();
}

bool CoordinatorLink::ResultReady(uint64_t task_id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return scheduler_.Done(task_id);
}

Status CoordinatorLink::TakeResult(uint64_t task_id, msg::TaskResult* result) {
  if (Status s = Await([&] { return ResultReady(task_id); }, "the result of task " + std::to_string(task_id));
      !s.ok())
    return s;
  std::lock_guard<std::mutex> lock(mu_);
  *result = std::move(tasks_in_flight_[task_id].result);
  tasks_in_flight_.erase(task_id);
  scheduler_.Forget(task_id);
  return Status::OK();
}

// Each question is on record before it is written: its answer can arrive before the write returns.
void CoordinatorLink::Send(const msg::LearnerCommand& command) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    commands_sent_[command.command_id()] = command;
  }
  WriteRetrying(*commands_, command);
}

void CoordinatorLink::Send(const msg::StateSampleRequest& request, uint32_t obs_dim) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_requests_sent_[request.request_id()] = {request, obs_dim};
  }
  WriteRetrying(*state_requests_, request);
}

void CoordinatorLink::Send(const msg::SgdChildRequest& request) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    sgd_requests_sent_[request.request_id()] = request;
  }
  WriteRetrying(*sgd_requests_, request);
}
void CoordinatorLink::Publish(const msg::CoordinatorStatus& status) { status_->WriteBestEffort(status); }

bool CoordinatorLink::Control(const msg::RunControl& control, std::chrono::milliseconds timeout) {
  // Acknowledgments come only from matched readers: a role whose reader never matched would miss the command
  // and nobody would know. Our own process's reader (RoleProcess), the learner's and every live worker's read
  // lcerl/control (monitors may too: the count is a floor).
  const int readers = 2 + alive_workers();
  const bool reached = control_->WaitForReaders(readers, timeout);
  if (!reached)
    spdlog::warn("run control {}: {} reader(s) of {} matched, fewer than this process's, the learner's and {} live "
                 "worker(s)'{}", control.command(), control_->matched_readers(), control_->info().name,
                 readers - 2, role_.UnmatchedPeerHint());
  if (Status s = control_->Write(control); !s.ok()) {
    spdlog::warn("run control {}: {}", control.command(), s.ToString());
    return false;
  }
  return control_->WaitForAcknowledgments(timeout) && reached;
}

bool CoordinatorLink::ReportArrived(uint64_t command_id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return reports_.count(command_id) > 0;
}

Status CoordinatorLink::TakeReport(uint64_t command_id, msg::LearnerReport* report) {
  if (Status s = Await([&] { return ReportArrived(command_id); },
                       "the learner's report on command " + std::to_string(command_id));
      !s.ok())
    return s;
  std::lock_guard<std::mutex> lock(mu_);
  *report = std::move(reports_[command_id]);
  reports_.erase(command_id);
  commands_sent_.erase(command_id);
  return Status::OK();
}

// Moves the entry for id out of arrived into *out; false when it has not arrived.
template <typename Msg>
bool TakeArrived(std::map<uint64_t, Msg>& arrived, uint64_t id, Msg* out) {
  auto it = arrived.find(id);
  if (it == arrived.end()) return false;
  *out = std::move(it->second);
  arrived.erase(it);
  return true;
}

bool CoordinatorLink::TakeStateReply(uint64_t request_id, msg::StateSampleReply* reply) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!TakeArrived(replies_, request_id, reply)) return false;
  state_requests_sent_.erase(request_id);
  return true;
}

bool CoordinatorLink::TakeSgdChild(uint64_t request_id, msg::ActorWeights* child) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!TakeArrived(sgd_children_, request_id, child)) return false;
  sgd_requests_sent_.erase(request_id);
  return true;
}

std::optional<msg::ActorWeights> CoordinatorLink::LatestWeights() const {
  std::lock_guard<std::mutex> lock(mu_);
  return weights_;
}

std::optional<uint64_t> CoordinatorLink::LatestWeightsVersion() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!weights_) return std::nullopt;
  return weights_->version();
}

bool CoordinatorLink::TakeProgress(msg::LearnerReport* progress) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!progress_arrived_) return false;
  *progress = std::move(progress_);
  progress_ = msg::LearnerReport();
  progress_.counted_steps(progress->counted_steps());
  progress_arrived_ = false;
  return true;
}

int CoordinatorLink::alive_workers() const {
  std::lock_guard<std::mutex> lock(mu_);
  return scheduler_.alive_workers();
}

TaskScheduler::Counters CoordinatorLink::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return scheduler_.counters();
}

void CoordinatorLink::RestoreCounters(const TaskScheduler::Counters& counters) {
  std::lock_guard<std::mutex> lock(mu_);
  scheduler_.set_counters(counters);
}

void CoordinatorLink::FillDelivery(ServiceReport* r) const {
  std::lock_guard<std::mutex> lock(mu_);
  r->tasks_reissued = scheduler_.counters().tasks_reissued;
  r->workers_lost = scheduler_.counters().workers_lost;
  r->assignments_lost = scheduler_.counters().assignments_lost;
  r->tasks_timed_out = scheduler_.counters().tasks_timed_out;
  r->results_refused = scheduler_.counters().results_refused;
  r->foreign_samples_dropped = foreign_samples_;
  r->weights_received = weights_latency_.count();
  r->weights_latency_p50_ms = weights_latency_.Percentile(0.5);
  r->weights_latency_p99_ms = weights_latency_.Percentile(0.99);
  for (const auto& [id, results] : scheduler_.ResultsPerWorker()) {
    WorkerDelivery& w = r->workers[id];
    w.results = results;
    auto beat = worker_status_.find(id);
    if (beat == worker_status_.end()) continue;
    const msg::WorkerStatus& st = beat->second;
    w.tasks_received = st.tasks_received();
    w.task_latency_p50_ms = st.task_latency_p50_ms();
    w.task_latency_p99_ms = st.task_latency_p99_ms();
    w.task_latency_max_ms = st.task_latency_max_ms();
    w.env_steps = st.env_steps();
  }
}

}  // namespace lcerl::coordinator
