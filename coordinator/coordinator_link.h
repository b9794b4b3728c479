// CoordinatorLink: the coordinator's DDS endpoints (docs/service.md, "Topics") and what has arrived on them.
// Tasks go to the rollout workers through a TaskScheduler (at most service.tasks_per_worker each; a worker silent
// for its lease is dead and its tasks are re-issued, as are tasks a live worker never received or did not answer
// within service.task_timeout_seconds; nothing goes out while the run is paused). Results, state-sample replies,
// SGD children and learner reports are kept by id until taken, and only when they answer what was sent and
// asked (answer_checks.h: a sample under our run id that does not is dropped and counted as foreign); the
// latest RL actor (lcerl/weights) is kept, and the learner's async progress reports are merged until taken.
// Await() blocks the caller on a condition and keeps the scheduler's housekeeping going meanwhile, so that every
// wait of the coordinator notices a stop, a failed task or a dead worker.
// The link knows no Algorithm 1: the coordinator service (coordinator_service.h) builds every message.
// Thread safety: one caller thread (the coordinator's run); the DDS callbacks only record arrivals.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/dds/message_types.h"
#include "common/dds/role_process.h"
#include "common/dds/typed_topic.h"
#include "common/util/latency.h"
#include "common/util/status.h"
#include "coordinator/answer_checks.h"
#include "coordinator/task_scheduler.h"

namespace lcerl::coordinator {

class ServiceMetrics;
struct ServiceReport;

class CoordinatorLink {
 public:
  // Creates every endpoint on role's participant; the workers' and the learner's status samples also go to
  // *metrics, which must outlive the link.
  static StatusOr<std::unique_ptr<CoordinatorLink>> Create(dds::RoleProcess& role,
                                                           const TaskScheduler::Options& scheduling,
                                                           ServiceMetrics* metrics);
  ~CoordinatorLink();

  // Blocks until done() holds. done() runs on the caller's thread without the link's lock, so it may call the
  // link; it is tried again at each arrival and at least every 50 ms. Between tries, lost workers' tasks are
  // re-issued, queued tasks dispatched and on_idle (SetIdleHook) called. Internal when a task failed or Fail()
  // was called, Unavailable when the process was asked to stop. waiting_for (say, "the result of task 12"): a
  // wait that lasts logs it every service.wait_warning_seconds (LongWait); time paused does not count.
  Status Await(const std::function<bool()>& done, const std::string& waiting_for = "");
  // Called between two tries of every Await() (the coordinator's status heartbeat).
  void SetIdleHook(std::function<void()> on_idle) { on_idle_ = std::move(on_idle); }
  // Makes every Await() from now on return Internal(message); the first message is kept.
  void Fail(const std::string& message);

  // The learner matched our command, state-request and SGD-request writers and we its report, reply and actor
  // writers; its first actor arrived; a worker has sent a heartbeat. PeersMissing() names what has not happened
  // yet ("" when ready): a peer that never authenticated or matched shows here.
  bool PeersReady() const { return PeersMissing().empty(); }
  std::string PeersMissing() const;

  // Queues a task (its task_id set by the caller, new in the run) for the next worker with room.
  void Submit(msg::Task task);
  bool ResultReady(uint64_t task_id) const;
  // Waits for the task's result and forgets the task.
  Status TakeResult(uint64_t task_id, msg::TaskResult* result);

  // Written until accepted (or the process is stopping): a lockstep peer waits for exactly these. Only an answer
  // to a request sent and not yet taken is kept. obs_dim: the states' expected width (0: not checked).
  void Send(const msg::LearnerCommand& command);
  void Send(const msg::StateSampleRequest& request, uint32_t obs_dim);
  void Send(const msg::SgdChildRequest& request);
  // The next sample replaces it: best effort.
  void Publish(const msg::CoordinatorStatus& status);
  // Run control (STOP at the end): written once, after waiting up to timeout for the control readers of the learner
  // and every live worker to match; false (and a warning naming the count) when they did not, when the write
  // failed or when it was not acknowledged within timeout.
  bool Control(const msg::RunControl& control, std::chrono::milliseconds timeout);

  bool ReportArrived(uint64_t command_id) const;
  // Waits for the learner's answer to the command.
  Status TakeReport(uint64_t command_id, msg::LearnerReport* report);
  // Non-blocking: false while the reply (SGD child) for request_id has not arrived.
  bool TakeStateReply(uint64_t request_id, msg::StateSampleReply* reply);
  bool TakeSgdChild(uint64_t request_id, msg::ActorWeights* child);
  // The newest RL actor on lcerl/weights (none before the learner's first).
  std::optional<msg::ActorWeights> LatestWeights() const;
  std::optional<uint64_t> LatestWeightsVersion() const;
  // Async mode: the learner's progress reports (command id 0) since the last call, merged: their measurements and
  // completed elite tasks in arrival order, the highest j. False when none arrived.
  bool TakeProgress(msg::LearnerReport* progress);

  int alive_workers() const;
  // What the scheduler did to keep every task running (checkpoints keep them across a resume).
  TaskScheduler::Counters counters() const;
  void RestoreCounters(const TaskScheduler::Counters& counters);
  // service.json's delivery figures: re-issues and losses, lcerl/weights latency, each worker's results and its
  // latest heartbeat's figures.
  void FillDelivery(ServiceReport* report) const;

 private:
  using Clock = std::chrono::steady_clock;
  // A submitted task's message and, once the scheduler says it is done, its result.
  struct TaskMessages {
    msg::Task task;
    msg::TaskResult result;
  };
  CoordinatorLink(dds::RoleProcess& role, const TaskScheduler::Options& scheduling, ServiceMetrics* metrics);
  Status CreateEndpoints();
  // Under mu_: what arrived. Each notifies the waiting Await().
  void OnResult(const msg::TaskResult& m);
  void OnProgress(const msg::LearnerReport& m);
  void OnHeartbeat(const msg::WorkerStatus& m);
  void OnReport(const msg::LearnerReport& m);
  void OnReply(const msg::StateSampleReply& m);
  void OnSgdChild(const msg::ActorWeights& m);
  // Counts a sample that answers nothing we asked; says why for the first few.
  void DropForeign(const char* topic, uint64_t id, const std::string& why);
  void DispatchLocked();
  template <typename Msg>
  void WriteRetrying(dds::TopicWriter<Msg>& writer, const Msg& m) {
    writer.WriteRetrying(m, [this] { return role_.stop_requested(); });
  }

  dds::RoleProcess& role_;
  ServiceMetrics* const metrics_;
  const double lease_seconds_;
  const AnswerLimits limits_;
  std::function<void()> on_idle_;

  std::unique_ptr<dds::TopicWriter<msg::Task>> tasks_;
  std::unique_ptr<dds::TopicWriter<msg::StateSampleRequest>> state_requests_;
  std::unique_ptr<dds::TopicWriter<msg::SgdChildRequest>> sgd_requests_;
  std::unique_ptr<dds::TopicWriter<msg::LearnerCommand>> commands_;
  std::unique_ptr<dds::TopicWriter<msg::CoordinatorStatus>> status_;
  std::unique_ptr<dds::TopicWriter<msg::RunControl>> control_;
  std::unique_ptr<dds::TopicReader<msg::TaskResult>> results_reader_;
  std::unique_ptr<dds::TopicReader<msg::StateSampleReply>> replies_reader_;
  std::unique_ptr<dds::TopicReader<msg::ActorWeights>> actors_reader_, weights_reader_;
  std::unique_ptr<dds::TopicReader<msg::LearnerReport>> reports_reader_;
  std::unique_ptr<dds::TopicReader<msg::WorkerStatus>> workers_reader_;
  std::unique_ptr<dds::TopicReader<msg::LearnerStatus>> learner_status_reader_;  // for metrics only

  mutable std::mutex mu_;  // everything below
  std::condition_variable arrived_;
  uint64_t arrivals_ = 0;  // counts every recorded arrival: Await() sleeps only while it does not change
  std::string failure_;
  TaskScheduler scheduler_;
  std::map<uint64_t, TaskMessages> tasks_in_flight_;        // submitted, result not yet taken
  std::map<std::string, msg::WorkerStatus> worker_status_;  // each worker's latest heartbeat (service.json)
  std::map<uint64_t, msg::StateSampleReply> replies_;
  std::map<uint64_t, msg::ActorWeights> sgd_children_;
  std::map<uint64_t, msg::LearnerReport> reports_;
  // What was sent and not yet answered and taken: the questions the answers above are checked against.
  std::map<uint64_t, msg::LearnerCommand> commands_sent_;
  std::map<uint64_t, std::pair<msg::StateSampleRequest, uint32_t>> state_requests_sent_;  // with the states' width
  std::map<uint64_t, msg::SgdChildRequest> sgd_requests_sent_;
  uint64_t learner_counted_ = 0;  // j in the learner's last accepted report
  uint64_t foreign_samples_ = 0;  // dropped by DropForeign
  std::optional<msg::ActorWeights> weights_;
  LatencyHistogram weights_latency_;  // lcerl/weights delivery to this process
  msg::LearnerReport progress_;       // async progress merged since the last TakeProgress()
  bool progress_arrived_ = false;
};

}  // namespace lcerl::coordinator
