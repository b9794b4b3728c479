#include "rollout_worker/worker_service.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/config/config.h"
#include "common/dds/actor_message.h"
#include "common/dds/vocabulary.h"
#include "common/env/registry.h"
#include "common/episode/evaluation.h"
#include "common/episode/task_options.h"
#include "common/util/latency.h"
#include "common/util/long_wait.h"
#include "rollout_worker/episode_runner.h"
#include "rollout_worker/generation_tasks.h"
#include "rollout_worker/rejoin_schedule.h"

namespace lcerl::rollout_worker {
namespace {

using Clock = std::chrono::steady_clock;


}  // namespace

class WorkerService::Impl {
 public:
  explicit Impl(dds::RoleProcess& role) : role_(role), config_(role.config()) {}
  Status Run();

 private:
  void TaskLoop();
  msg::TaskResult Execute(const msg::Task& task, env::Env& env);
  void RunElite(const msg::Task& task, const dds::WireActor& actor, env::Env& env, msg::TaskResult* result);
  void OnTask(const msg::Task& task);
  // The writers and the task reader on role_.participant(); Close before the participant goes.
  Status OpenEndpoints();
  void CloseEndpoints();
  // The peers this worker lacks, named ("" when it has every one it needs).
  std::string MissingPeers() const;
  // Leaves the domain and joins it again (RoleProcess::Rejoin) if no task is held; false if one is (try later).
  StatusOr<bool> RejoinIfIdle(const std::string& missing, double seconds);

  dds::RoleProcess& role_;
  const config::RunConfig& config_;
  std::string worker_id_;
  std::unique_ptr<dds::TopicWriter<msg::TaskResult>> results_;
  std::unique_ptr<dds::TopicWriter<msg::TransitionBatch>> transitions_;
  std::unique_ptr<dds::TopicWriter<msg::WorkerStatus>> status_;
  std::unique_ptr<dds::TopicReader<msg::Task>> tasks_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<msg::Task> queue_;  // bounded: the coordinator assigns at most tasks_per_worker at a time
  size_t queue_limit_ = 1;
  int running_ = 0;
  bool rejoining_ = false;  // the endpoints are being made again: no task starts
  // Rejoined while the coordinator knew this worker: no heartbeat until the new task reader matched its writer,
  // or the coordinator (its lease not yet run out) could send a task to a reader not yet there. Main thread only.
  bool hold_heartbeats_ = false;
  uint64_t done_ = 0, env_steps_ = 0, dropped_ = 0;
  uint64_t received_ = 0;
  LatencyHistogram task_latency_;  // delivery of this worker's own tasks (each carries an actor)
  std::mutex transitions_mu_;  // sequence numbers are per writer: assign and write under one lock
  bool warned_no_transition_reader_ = false;  // under transitions_mu_
  uint64_t next_sequence_ = 0;
  // Test hooks (worker_service.h), tried in this order at the first transition batch of this worker's first ELITE
  // task: the worker that creates a hook's claim file raises its signal there, once the learner acknowledged the
  // batch (so that the re-issued task repeats transitions the learner already holds). Emptied at that batch.
  struct EliteHook {
    int signal = 0;
    std::string claim_file;
  };
  std::vector<EliteHook> elite_hooks_;
  // The signal of the first hook whose claim file this worker created (its pid written in it), or 0; disarms all.
  int ClaimEliteHook();
};

namespace {

// Whether a coordinator of the run is there (a writer matched on lcerl/tasks), with a log line when that changes
// and a warning every service.wait_warning_seconds while none is; Leave() once none was seen for
// idle_exit_seconds (> 0).
class CoordinatorWatch {
 public:
  CoordinatorWatch(const config::ServiceConfig& service, std::string run_id, std::string hint)
      : idle_exit_seconds_(service.worker_idle_exit_seconds()), wait_(service.wait_warning_seconds()),
        run_id_(std::move(run_id)), hint_(std::move(hint)) {}

  bool Leave(bool coordinator_present) {
    const auto now = Clock::now();
    if (coordinator_present) {
      if (!present_) spdlog::info("coordinator of run {} found", run_id_);
      present_ = true;
      seen_ = now;
      wait_.Restart();
      return false;
    }
    if (present_) spdlog::warn("coordinator of run {} gone", run_id_);
    present_ = false;
    const double idle = std::chrono::duration<double>(now - seen_).count();
    if (idle_exit_seconds_ > 0 && idle >= idle_exit_seconds_) {
      spdlog::warn("no coordinator of run {} for {:.0f} s (service.worker_idle_exit_seconds): leaving", run_id_, idle);
      return true;
    }
    wait_.Tick([&] { return "a coordinator of run " + run_id_ + " (a writer of lcerl/tasks)" + hint_; });
    return false;
  }

 private:
  const double idle_exit_seconds_;
  LongWait wait_;  // since the coordinator was last seen (or the start)
  const std::string run_id_, hint_;
  bool present_ = false;
  Clock::time_point seen_ = Clock::now();
};

}  // namespace

WorkerService::WorkerService(dds::RoleProcess& role) : impl_(std::make_unique<Impl>(role)) {}
WorkerService::~WorkerService() = default;
Status WorkerService::Run() { return impl_->Run(); }

void WorkerService::Impl::OnTask(const msg::Task& task) {
  if (task.worker_id() != worker_id_) return;  // assigned to another worker
  std::lock_guard<std::mutex> lock(mu_);
  task_latency_.Add(MillisecondsSince(task.publish_time_ns()));
  ++received_;
  if (queue_.size() >= queue_limit_) {
    if (dropped_++ % 100 == 0) spdlog::error("task queue full ({}): dropping task {}", queue_limit_, task.task_id());
    return;
  }
  queue_.push_back(task);
  cv_.notify_one();
}

Status WorkerService::Impl::Run() {
  worker_id_ = role_.process_id();
  for (const auto& [variable, signal] : {std::pair{"LCERL_TEST_WORKER_KILL_IN_ELITE", SIGKILL},
                                          std::pair{"LCERL_TEST_WORKER_STOP_IN_ELITE", SIGSTOP}}) {
    if (const char* claim_file = std::getenv(variable); claim_file != nullptr && *claim_file != '\0')
      elite_hooks_.push_back({signal, claim_file});
  }
  const int slots = std::max(1, config_.service().tasks_per_worker());
  queue_limit_ = static_cast<size_t>(4 * slots);
  // Checked before the threads start so that a bad task name fails the process at once.
  if (auto probe = env::MakeEnv(config_.task().name(), episode::TaskOptionsFromConfig(config_.task())); !probe.ok()) return probe.status();
  if (Status s = OpenEndpoints(); !s.ok()) return s;

  std::vector<std::thread> threads;
  for (int i = 0; i < slots; ++i) threads.emplace_back([this] { TaskLoop(); });
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  msg::WorkerStatus heartbeat;
  heartbeat.run_id(role_.run_id());
  heartbeat.worker_id(worker_id_);
  heartbeat.host(host);
  uint64_t last_steps = 0;
  auto last = Clock::now();
  spdlog::info("worker {} ready: {} task slot(s) on {}", worker_id_, slots, config_.task().name());
  CoordinatorWatch watch(config_.service(), role_.run_id(), role_.UnmatchedPeerHint());
  LongWait no_transition_reader(config_.service().wait_warning_seconds());  // since lcerl/transitions had a reader
  RejoinSchedule rejoin(config_.service().rejoin_seconds(), Clock::now());
  do {
    if (const std::string missing = MissingPeers(); missing.empty()) {
      rejoin.Connected(Clock::now());
    } else if (rejoin.Due(Clock::now())) {
      auto rejoined = RejoinIfIdle(missing, rejoin.WaitedSeconds(Clock::now()));
      if (!rejoined.ok()) {  // the stop was requested before any task thread could use the missing endpoints
        cv_.notify_all();
        for (auto& t : threads) t.join();
        CloseEndpoints();
        return rejoined.status();
      }
      if (*rejoined) rejoin.Rejoined(Clock::now());
    }
    if (watch.Leave(tasks_->matched_writers() > 0)) {
      role_.RequestStop();
      break;
    }
    const int transition_readers = transitions_->matched_readers();
    if (transition_readers > 0) {
      no_transition_reader.Restart();
    } else {
      no_transition_reader.Tick([&] {
        return "a reader of " + std::string(transitions_->info().name) +
               " (the learner's): without one the coordinator gives this worker no task" + role_.UnmatchedPeerHint();
      });
    }
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    heartbeat.env_steps(env_steps_);
    // Held = running + queued: the coordinator reads "holds nothing, finished nothing" as a lost assignment.
    heartbeat.tasks_running(static_cast<uint32_t>(running_ + queue_.size()));
    heartbeat.tasks_done(done_);
    heartbeat.env_steps_per_second(dt > 0 ? (env_steps_ - last_steps) / dt : 0);
    heartbeat.tasks_received(received_);
    heartbeat.task_latency_p50_ms(task_latency_.Percentile(0.5));
    heartbeat.task_latency_p99_ms(task_latency_.Percentile(0.99));
    heartbeat.task_latency_max_ms(task_latency_.max_ms());
    heartbeat.transition_readers(static_cast<uint32_t>(transition_readers));
    last_steps = env_steps_;
    last = now;
    if (hold_heartbeats_ && tasks_->matched_writers() == 0) continue;  // (the loop's condition still sleeps)
    hold_heartbeats_ = false;
    status_->WriteBestEffort(heartbeat);
  } while (role_.SleepFor(std::chrono::milliseconds(500)));
  cv_.notify_all();
  for (auto& t : threads) t.join();
  CloseEndpoints();
  spdlog::info("stopped after {} tasks", done_);
  return Status::OK();
}

Status WorkerService::Impl::OpenEndpoints() {
  auto& part = role_.participant();
  auto results = dds::TopicWriter<msg::TaskResult>::Create(part, dds::TopicId::kTaskResults);
  if (!results.ok()) return results.status();
  results_ = std::move(*results);
  auto transitions = dds::TopicWriter<msg::TransitionBatch>::Create(part, dds::TopicId::kTransitions);
  if (!transitions.ok()) return transitions.status();
  transitions_ = std::move(*transitions);
  auto status = dds::TopicWriter<msg::WorkerStatus>::Create(part, dds::TopicId::kWorkerStatus);
  if (!status.ok()) return status.status();
  status_ = std::move(*status);
  // The task reader last: a task that arrives finds every writer its answer needs.
  auto tasks = dds::TopicReader<msg::Task>::Create(part, dds::TopicId::kTasks, role_.run_id(),
                                                    [this](const msg::Task& t) { OnTask(t); });
  if (!tasks.ok()) return tasks.status();
  tasks_ = std::move(*tasks);
  return Status::OK();
}

void WorkerService::Impl::CloseEndpoints() {
  tasks_.reset();  // first: no task arrives once the writers are gone
  status_.reset();
  transitions_.reset();
  results_.reset();
}

std::string WorkerService::Impl::MissingPeers() const {
  std::vector<std::string> missing;
  if (tasks_->matched_writers() == 0) missing.push_back("the coordinator's task writer");
  if (results_->matched_readers() == 0) missing.push_back("a result reader");
  if (status_->matched_readers() == 0) missing.push_back("a heartbeat reader");
  if (transitions_->matched_readers() == 0) missing.push_back("the learner's transition reader");
  std::string text;
  for (size_t i = 0; i < missing.size(); ++i) text += (i == 0 ? "" : ", ") + missing[i];
  return text;
}

StatusOr<bool> WorkerService::Impl::RejoinIfIdle(const std::string& missing, double seconds) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (running_ > 0 || !queue_.empty()) return false;  // a task holds the writers; its end is a better time
    rejoining_ = true;
  }
  spdlog::warn("unmatched for {:.0f} s: {}; leaving the domain and joining it again with a new participant "
               "(service.rejoin_seconds; rejoin {}){}",
               seconds, missing, role_.rejoins() + 1, role_.UnmatchedPeerHint());
  hold_heartbeats_ = tasks_->matched_writers() > 0 && status_->matched_readers() > 0;
  // The last task's result and transitions may still be on their way: deleting a writer does not wait for them.
  results_->WaitForAcknowledgments(std::chrono::seconds(2));
  transitions_->WaitForAcknowledgments(std::chrono::seconds(2));
  CloseEndpoints();
  Status s = role_.Rejoin();
  if (s.ok()) s = OpenEndpoints();
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!s.ok()) role_.RequestStop();  // before a task thread may go on: some endpoints are missing
    rejoining_ = false;
  }
  cv_.notify_all();
  if (!s.ok()) return Status::Unavailable("rejoining the domain: " + s.message());
  return true;
}

void WorkerService::Impl::TaskLoop() {
  auto made = env::MakeEnv(config_.task().name(), episode::TaskOptionsFromConfig(config_.task()));
  if (!made.ok()) return spdlog::error("{}", made.status().ToString());
  std::unique_ptr<env::Env> env = std::move(*made);
  for (;;) {
    msg::Task task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(100),
                   [&] { return (!queue_.empty() && !rejoining_) || role_.stop_requested(); });
      if (role_.stop_requested()) return;
      if (queue_.empty() || rejoining_) continue;
      task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    msg::TaskResult result = Execute(task, *env);
    results_->WaitForReaders(1, std::chrono::seconds(10));
    if (!results_->WriteRetrying(result, [this] { return role_.stop_requested(); })) return;
    std::lock_guard<std::mutex> lock(mu_);
    --running_;
    ++done_;
    env_steps_ += result.env_steps();
  }
}

msg::TaskResult WorkerService::Impl::Execute(const msg::Task& task, env::Env& env) {
  msg::TaskResult result;
  result.run_id(role_.run_id());
  result.task_id(task.task_id());
  result.worker_id(worker_id_);
  auto actor = dds::ActorOfTask(task);
  if (!actor.ok() || actor->shape.input_dim() != env.spec().obs_dim ||
      actor->shape.output_dim() != env.spec().action_dim) {
    result.ok(false);
    result.error(actor.ok() ? "actor does not fit task " + env.spec().name : actor.status().message());
    return result;
  }
  const uint64_t seed = config_.seed();
  const nn::MlpShape& shape = actor->shape;
  int64_t env_steps = 0;
  // One fitness evaluation of generation g's resets; its steps are recorded one evaluation at a time, the
  // granularity at which EVERY_STEP counting passes curve points (as the reference runner does).
  auto fitness_of = [&](const std::vector<float>& params, int episodes) {
    const int64_t before = env_steps;
    const double f = GenerationFitness(env, shape, params.data(), seed, task.generation(), episodes, &env_steps);
    result.fitness_call_steps().push_back(static_cast<uint64_t>(env_steps - before));
    return f;
  };
  if (task.kind() == dds::task_kind::kEvaluate) {
    result.fitness(fitness_of(actor->params, static_cast<int>(task.episodes())));
    result.evaluations(1);
  } else if (task.kind() == dds::task_kind::kMutate) {
    MutationOptions options = MutationOptionsFromConfig(config_.lcerl());
    options.mutation = task.mutation() == dds::mutation::kProximal ? config::PROXIMAL : config::DOPM;
    options.sigma = task.sigma();
    const int episodes = static_cast<int>(std::max<uint32_t>(1, task.episodes()));
    const MutationResult child = MutateChild(
        shape, actor->params, task.states(), task.f_before(), options, seed, task.seed(),
        [&](const std::vector<float>& params) { return fitness_of(params, episodes); });
    result.fitness(child.fitness);
    result.mutation_winner(MutationWinnerName(child.winner));
    for (const MutationRound& r : child.rounds) {
      result.round_sigma().push_back(r.sigma);
      result.round_alpha().push_back(r.alpha);
      result.round_f_plus().push_back(r.f_plus);
      result.round_f_minus().push_back(r.f_minus);
    }
    result.evaluations(static_cast<uint32_t>(2 * child.rounds.size()));
    dds::WireActor adopted = *actor;
    adopted.params = child.params;
    adopted.origin = std::string(task.mutation() == dds::mutation::kProximal ? dds::origin::kProximal
                                                                              : dds::origin::kDopm);
    dds::SetResultActor(adopted, &result);
  } else if (task.kind() == dds::task_kind::kElite) {
    RunElite(task, *actor, env, &result);
    env_steps = static_cast<int64_t>(result.step_returns().size());
  } else {  // MEASURE
    ActorPolicy policy(shape, actor->params.data(), env.spec());
    const episode::EvalResult eval = episode::EvaluatePolicy(
        env, [&policy](const float* obs, float* action) { policy(obs, action); }, task.seed(),
        static_cast<int>(task.episodes()));
    result.fitness(eval.return_mean);
    result.return_std(eval.return_std);
    env_steps = eval.env_steps;
  }
  result.env_steps(static_cast<uint64_t>(env_steps));
  result.ok(std::isfinite(result.fitness()));
  if (!result.ok()) result.error("non-finite return");
  return result;
}

int WorkerService::Impl::ClaimEliteHook() {
  int claimed = 0;
  for (const EliteHook& hook : elite_hooks_) {
    const int fd = open(hook.claim_file.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) continue;  // another worker holds it (or the path is bad: then nobody does)
    const std::string pid = std::to_string(getpid());
    const bool written = write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
    close(fd);
    if (written) claimed = hook.signal;
    break;
  }
  elite_hooks_.clear();
  return claimed;
}

void WorkerService::Impl::RunElite(const msg::Task& task, const dds::WireActor& actor, env::Env& env,
                                   msg::TaskResult* result) {
  const env::TaskSpec& spec = env.spec();
  const uint32_t batch_size = static_cast<uint32_t>(std::max(1, config_.service().transition_batch()));
  msg::TransitionBatch batch;
  batch.run_id(role_.run_id());
  batch.worker_id(worker_id_);
  batch.actor_id(actor.id);
  batch.task_id(task.task_id());
  batch.obs_dim(static_cast<uint32_t>(spec.obs_dim));
  batch.act_dim(static_cast<uint32_t>(spec.action_dim));
  uint32_t step = 0;
  bool stopped = false;
  auto flush = [&](bool episode_end) {
    batch.episode_end(episode_end);
    batch.publish_time_ns(RealtimeNs());
    std::lock_guard<std::mutex> lock(transitions_mu_);
    batch.sequence_number(next_sequence_++);
    if (!transitions_->WaitForReaders(1, std::chrono::seconds(10)) && !warned_no_transition_reader_) {
      warned_no_transition_reader_ = true;
      spdlog::warn("no reader of {} matched in 10 s: task {}'s transitions go out unread{}", transitions_->info().name,
                   task.task_id(), role_.UnmatchedPeerHint());
    }
    if (!transitions_->WriteRetrying(batch, [this] { return role_.stop_requested(); })) stopped = true;
    if (!elite_hooks_.empty()) {
      if (const int signal = ClaimEliteHook(); signal != 0) {
        transitions_->WaitForAcknowledgments(std::chrono::seconds(5));
        spdlog::warn("test hook: {} this worker in task {} after {} transition(s)",
                     signal == SIGKILL ? "killing" : "stopping", task.task_id(), step);
        std::raise(signal);  // a stopped worker, woken, goes on without the hook
      }
    }
    batch.first_step(step);
    batch.count(0);
    batch.obs().clear();
    batch.actions().clear();
    batch.rewards().clear();
    batch.next_obs().clear();
    batch.terminated().clear();
    batch.truncated().clear();
  };
  batch.first_step(0);
  batch.count(0);
  ElitePolicy policy(actor.shape, actor.params.data(), spec, config::EliteExplorationNoise(config_),
                     config_.seed(), task.seed());
  const EpisodeResult episode = RunEpisode(
      env, policy.reset_rng(), [&policy](const float* obs, float* action) { policy(obs, action); },
      [&](const StepRecord& s) {
        batch.obs().insert(batch.obs().end(), s.obs, s.obs + spec.obs_dim);
        batch.actions().insert(batch.actions().end(), s.action, s.action + spec.action_dim);
        batch.rewards().push_back(s.reward);
        batch.next_obs().insert(batch.next_obs().end(), s.next_obs, s.next_obs + spec.obs_dim);
        batch.terminated().push_back(s.terminated);
        batch.truncated().push_back(s.truncated);
        batch.count(batch.count() + 1);
        result->step_returns().push_back(s.episode_return);
        ++step;
        const bool end = s.terminated || s.truncated;
        if (batch.count() == batch_size || end) flush(end);
        return !stopped;
      });
  result->fitness(episode.episode_return);
  result->episode_returns({episode.episode_return});
  result->evaluations(1);
}

}  // namespace lcerl::rollout_worker
