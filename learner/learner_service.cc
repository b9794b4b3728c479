#include "learner/learner_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <variant>
#include <vector>

#include "common/config/config.h"
#include "common/dds/actor_message.h"
#include "common/dds/vocabulary.h"
#include "common/env/registry.h"
#include "common/episode/episode_runner.h"
#include "common/episode/evaluation.h"
#include "common/episode/task_options.h"
#include "common/io/checkpoint_file.h"
#include "common/util/latency.h"
#include "common/util/test_hooks.h"
#include "learner/learner_state.pb.h"
#include "learner/cpu_affinity.h"
#include "learner/elite_inbox.h"
#include "learner/rl_trainer.h"
#include "learner/sgd_mutation.h"
#include "learner/side_thread.h"
#include "learner/state_sampling.h"

namespace lcerl::learner {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the lifetime of this object to *total.
class ScopedSeconds {
 public:
  explicit ScopedSeconds(double* total) : total_(total) {}
  ~ScopedSeconds() { *total_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double* total_;
  Clock::time_point start_ = Clock::now();
};

// A reply to the coordinator: once its reader matched (or 10 s passed), written until accepted or stopping.
template <typename Writer, typename Msg>
bool WriteRetrying(Writer& writer, const Msg& m, const dds::RoleProcess& role) {
  writer.WaitForReaders(1, std::chrono::seconds(10));
  return writer.WriteRetrying(m, [&role] { return role.stop_requested(); });
}

// service.side_thread, with AUTO resolved against the number of CPUs this process may run on.
bool UseSideThread(const config::RunConfig& config, size_t usable_cpus) {
  switch (config.service().side_thread()) {
    case config::SIDE_THREAD_ON:
      return true;
    case config::SIDE_THREAD_OFF:
      return false;
    default:
      return usable_cpus > static_cast<size_t>(std::max(1, config.td3().threads()));
  }
}

}  // namespace

class LearnerService::Impl {
 public:
  explicit Impl(dds::RoleProcess& role) : role_(role), config_(role.config()) {}
  Status Run();

 private:
  using Request = std::variant<msg::LearnerCommand, msg::SgdChildRequest, msg::StateSampleRequest>;
  void Enqueue(Request r);
  void OnTransitions(const msg::TransitionBatch& b);
  void Execute(const msg::LearnerCommand& c);
  void Answer(const msg::SgdChildRequest& r);
  void Answer(const msg::StateSampleRequest& r);
  void MaybeEvaluate(msg::LearnerReport* report);
  // The learning curve's point at j = label: the RL actor's evaluation, into report (or, on the side thread, into
  // side_evals_ for a later report).
  void Measure(int64_t label, msg::LearnerReport* report);
  void TakeSideEvals(msg::LearnerReport* report);  // moves finished side-thread evaluations into report
  void PublishChild(dds::WireActor child, uint64_t request_id);
  // Pins the update thread (one lane; two lanes are pinned by Td3's executor) and, in async mode with
  // service.side_thread, starts the side thread on the CPUs the updates do not use.
  void PlaceThreads(const std::vector<int>& allowed_cpus);
  // Async mode (RUN_ASYNC): the RL actor's episodes, with up to kElitesPerRlStep arrived elite transitions and the
  // queued requests served after each of its steps, until the budget.
  void RunAsync(msg::LearnerReport* report);
  // Stores up to `limit` arrived elite transitions (lowest task id first); completed tasks go into report.
  void IngestArrived(int limit, msg::LearnerReport* report);
  void ServeRequests();  // answers queued SGD-child and state-sample requests; commands stay queued
  // Sends report's measurements and completed tasks as a progress report (command_id 0), then clears them;
  // with nothing to send, only when forced (after each RL episode: the coordinator's j and gate).
  void SendProgress(msg::LearnerReport* report, bool force = false);
  // One stored transition of the RL actor or an elite, then its update (lockstep: one; async: per
  // service.update_to_data_ratio); false once the budget is reached.
  bool OnStep(const float* obs, const float* action, float reward, const float* next_obs, bool terminated, bool rl);
  void PublishActor();
  void PublishStatus();
  // Checkpoints (docs/service.md, "Checkpoints"): learner-<sequence>.ckpt in <output_dir>/checkpoints, taken
  // between two commands; the newest three are kept (the coordinator commits a sequence after the learner wrote
  // it, so one more than its two may be needed to fall back). Restore answers RESTORE: only a fresh learner loads
  // a checkpoint, which must have been taken just before command c.command_id().
  Status SaveCheckpoint(uint64_t sequence, uint64_t next_command);
  void Restore(const msg::LearnerCommand& c);
  Status LoadCheckpoint(uint64_t sequence, uint64_t command_id);
  std::string CheckpointDir() const { return config_.output_dir() + "/checkpoints"; }
  // The report's counters and in-run figures (j, updates, actor version, duplicates, time in updates, transport).
  void FillCounters(msg::LearnerReport* report);
  double RunSeconds() const;

  dds::RoleProcess& role_;
  const config::RunConfig& config_;
  int64_t budget_ = 0;
  std::unique_ptr<env::Env> rl_env_, eval_env_;
  std::unique_ptr<RlTrainer> trainer_;
  nn::MlpShape actor_shape_, critic_shape_;
  int64_t counted_ = 0, next_eval_ = 0, last_row_ = -1;
  uint64_t next_command_ = 1;
  // Test hook (LCERL_TEST_LEARNER_KILL_AT_STEP=j): SIGKILL itself when its j reaches this, a crash mid-run.
  int64_t kill_at_step_ = -1;
  bool async_ = false;
  double update_to_data_ = 1, update_credit_ = 0;
  uint64_t next_version_ = 0, published_version_ = 0;

  std::unique_ptr<dds::TopicWriter<msg::ActorWeights>> weights_, actors_;
  std::unique_ptr<dds::TopicWriter<msg::StateSampleReply>> state_replies_;
  std::unique_ptr<dds::TopicWriter<msg::LearnerReport>> reports_;
  std::unique_ptr<dds::TopicWriter<msg::LearnerStatus>> status_;
  std::unique_ptr<dds::TopicReader<msg::LearnerCommand>> commands_;
  std::unique_ptr<dds::TopicReader<msg::SgdChildRequest>> sgd_requests_;
  std::unique_ptr<dds::TopicReader<msg::StateSampleRequest>> state_requests_;
  std::unique_ptr<dds::TopicReader<msg::TransitionBatch>> transitions_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Request> inbox_;                    // bounded by the command topics' history (64 each)
  std::unique_ptr<EliteInbox> elites_;  // ELITE tasks' transitions, exactly once (made with the env)
  uint64_t rejected_ = 0;
  // In-run transport figures (under mu_): TransitionBatch delivery latency and volume.
  LatencyHistogram transition_latency_;
  uint64_t transition_batches_ = 0, transitions_received_ = 0;
  std::optional<Clock::time_point> run_start_;  // the first command's arrival: busy fraction's denominator
  std::optional<Clock::time_point> first_update_;  // the warm-up's end: the update phase's busy fraction
  // Where the rest of the learner's time goes (the log's last line); with a side thread, only it adds to them.
  double eval_seconds_ = 0, sgd_seconds_ = 0;
  struct EvalRow {
    int64_t label;
    int64_t counted;  // j when measured
    double mean, std;
  };
  std::vector<EvalRow> side_evals_;  // under mu_: evaluations the side thread finished, not reported yet
  Clock::time_point last_status_ = Clock::now(), rate_since_ = Clock::now();
  int64_t rate_updates_ = 0;
  static constexpr size_t kMaxPendingTasks = 256;
  // Async mode with service.side_thread: SGD children and evaluations beside the updates. Declared last so that it
  // is destroyed (its queued jobs run) while everything its jobs use still exists.
  std::unique_ptr<SideThread> side_;
};

LearnerService::LearnerService(dds::RoleProcess& role) : impl_(std::make_unique<Impl>(role)) {}
LearnerService::~LearnerService() = default;
Status LearnerService::Run() { return impl_->Run(); }

void LearnerService::Impl::Enqueue(Request r) {
  std::lock_guard<std::mutex> lock(mu_);
  inbox_.push_back(std::move(r));
  cv_.notify_all();
}

void LearnerService::Impl::OnTransitions(const msg::TransitionBatch& b) {
  std::lock_guard<std::mutex> lock(mu_);
  transition_latency_.Add(MillisecondsSince(b.publish_time_ns()));
  ++transition_batches_;
  transitions_received_ += b.count();
  const EliteInbox::Offered offered = elites_->Offer(b);
  const char* problem = nullptr;
  switch (offered.verdict) {
    case EliteInbox::Verdict::kWrongShape: problem = "wrong dimensions"; break;
    case EliteInbox::Verdict::kGap: problem = "a gap (an earlier batch is missing)"; break;
    case EliteInbox::Verdict::kFull: problem = "no room: too many unapplied tasks"; break;
    default: break;
  }
  if (problem) {
    if (rejected_++ % 100 == 0)
      spdlog::error("transitions of task {} (steps {}+{}) dropped: {}", b.task_id(), b.first_step(), b.count(), problem);
    return;
  }
  if (offered.taken > 0) cv_.notify_all();
}

Status LearnerService::Impl::Run() {
  if (config_.algorithm() != config::LCERL) return Status::InvalidArgument("the service runs LCERL configs only");
  budget_ = config_.budget().counted_steps();
  kill_at_step_ = TestHookStep("LCERL_TEST_LEARNER_KILL_AT_STEP");
  async_ = config_.service().mode() == config::ASYNC;
  if (async_ && config_.budget().counting() == config::EVERY_STEP)
    return Status::InvalidArgument("budget.counting EVERY_STEP needs service.mode LOCKSTEP (async mode counts "
                                   "PAPER_LITERAL only)");
  update_to_data_ = config_.service().update_to_data_ratio();
  if (!(update_to_data_ > 0 && update_to_data_ <= 1000))
    return Status::InvalidArgument("service.update_to_data_ratio must be in (0, 1000]");
  const env::TaskOptions options = episode::TaskOptionsFromConfig(config_.task());
  for (auto* e : {&rl_env_, &eval_env_}) {
    auto made = env::MakeEnv(config_.task().name(), options);
    if (!made.ok()) return made.status();
    *e = std::move(*made);
  }
  // Before the trainer exists: its TD3 lanes pin this thread to one CPU, and threads inherit their creator's CPUs.
  const std::vector<int> allowed_cpus = AllowedCpus();
  auto trainer = RlTrainer::Create(config_, rl_env_->spec());
  if (!trainer.ok()) return trainer.status();
  trainer_ = std::move(*trainer);
  actor_shape_ = trainer_->td3().actor_shape();
  critic_shape_ = trainer_->td3().critic_shape();

  auto& part = role_.participant();
  const std::string& run = role_.run_id();
#define LCERL_MAKE(member, Type, topic)                                \
  {                                                                    \
    auto made = dds::TopicWriter<Type>::Create(part, dds::TopicId::topic); \
    if (!made.ok()) return made.status();                              \
    member = std::move(*made);                                         \
  }
  LCERL_MAKE(weights_, msg::ActorWeights, kWeights)
  LCERL_MAKE(actors_, msg::ActorWeights, kActors)
  LCERL_MAKE(state_replies_, msg::StateSampleReply, kStateReplies)
  LCERL_MAKE(reports_, msg::LearnerReport, kLearnerReports)
  LCERL_MAKE(status_, msg::LearnerStatus, kLearnerStatus)
#undef LCERL_MAKE
  auto commands = dds::TopicReader<msg::LearnerCommand>::Create(part, dds::TopicId::kLearnerCommands, run,
                                                                [this](const msg::LearnerCommand& m) { Enqueue(m); });
  if (!commands.ok()) return commands.status();
  commands_ = std::move(*commands);
  auto sgd = dds::TopicReader<msg::SgdChildRequest>::Create(part, dds::TopicId::kSgdRequests, run,
                                                            [this](const msg::SgdChildRequest& m) { Enqueue(m); });
  if (!sgd.ok()) return sgd.status();
  sgd_requests_ = std::move(*sgd);
  auto states = dds::TopicReader<msg::StateSampleRequest>::Create(
      part, dds::TopicId::kStateRequests, run, [this](const msg::StateSampleRequest& m) { Enqueue(m); });
  if (!states.ok()) return states.status();
  state_requests_ = std::move(*states);
  elites_ = std::make_unique<EliteInbox>(rl_env_->spec().obs_dim, rl_env_->spec().action_dim, kMaxPendingTasks);
  auto transitions = dds::TopicReader<msg::TransitionBatch>::Create(
      part, dds::TopicId::kTransitions, run, [this](const msg::TransitionBatch& m) { OnTransitions(m); });
  if (!transitions.ok()) return transitions.status();
  transitions_ = std::move(*transitions);
  PlaceThreads(allowed_cpus);
  PublishActor();  // version 0: the initial actor, for late joiners and monitors
  spdlog::info("learner ready: {} (obs {}, act {}), budget {} counted steps", config_.task().name(),
               rl_env_->spec().obs_dim, rl_env_->spec().action_dim, budget_);

  while (!role_.stop_requested()) {
    Request request;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return !inbox_.empty(); });
      if (inbox_.empty()) {
        lock.unlock();
        PublishStatus();
        continue;
      }
      request = std::move(inbox_.front());
      inbox_.pop_front();
    }
    if (auto* c = std::get_if<msg::LearnerCommand>(&request)) {
      if (c->kind() == dds::learner_command::kRestore) {
        Restore(*c);
        continue;
      }
      if (c->command_id() < next_command_) continue;  // a repeat
      if (c->command_id() > next_command_) {
        spdlog::warn("command {} arrived before {}", c->command_id(), next_command_);
        continue;
      }
      if (!run_start_) run_start_ = Clock::now();
      Execute(*c);
      ++next_command_;
    } else if (auto* s = std::get_if<msg::SgdChildRequest>(&request)) {
      Answer(*s);
    } else {
      Answer(std::get<msg::StateSampleRequest>(request));
    }
    PublishStatus();
  }
  transitions_.reset();
  state_requests_.reset();
  sgd_requests_.reset();
  commands_.reset();
  const bool beside = side_ != nullptr;
  side_.reset();  // after its last jobs: the figures below are final
  const double run_seconds = RunSeconds();
  spdlog::info("stopped at {} counted steps, {} updates; {:.1f} s of {:.1f} s in updates ({:.1f} % busy), {:.1f} s "
               "in learning-curve evaluations, {:.1f} s making SGD children{}",
               counted_, trainer_->td3().updates(), trainer_->update_seconds(), run_seconds,
               run_seconds > 0 ? 100 * trainer_->update_seconds() / run_seconds : 0.0, eval_seconds_, sgd_seconds_,
               beside ? " (both on the side thread, beside the updates)" : "");
  return Status::OK();
}

void LearnerService::Impl::PlaceThreads(const std::vector<int>& allowed_cpus) {
  std::vector<int> update_cpus = trainer_->td3().lanes().lane_cpus();  // 2 lanes: pinned by the executor
  if (update_cpus.empty()) {
    // One lane: this thread keeps the CPU it runs on (unpinned beside the workers, updates cost 36 % more).
    update_cpus = CpusFromCurrent(1);
    if (!PinThread(pthread_self(), update_cpus)) update_cpus.clear();
  }
  if (!async_ || !UseSideThread(config_, allowed_cpus.size())) return;
  // At most one generation's SGD children and an evaluation or two wait; a fuller queue holds the updates back.
  side_ = std::make_unique<SideThread>(static_cast<size_t>(config_.lcerl().population_size()) + 4);
  std::vector<int> others;
  for (int cpu : allowed_cpus) {
    if (std::find(update_cpus.begin(), update_cpus.end(), cpu) == update_cpus.end()) others.push_back(cpu);
  }
  // Set either way: created by this (pinned) thread, the side thread would otherwise share its CPU. With none to
  // spare (side_thread ON) it may run anywhere the process may.
  side_->PinTo(others.empty() ? allowed_cpus : others);
  std::string where = others.empty() ? "anywhere (no CPU beside the updates')" : "on CPU";
  for (int cpu : others) where += " " + std::to_string(cpu);
  spdlog::info("SGD children and learning-curve evaluations run on a side thread (service.side_thread), {}", where);
}

void LearnerService::Impl::Measure(int64_t label, msg::LearnerReport* report) {
  last_row_ = label;
  // The actor as it is at j = label; the evaluation reads only this copy and eval_env_ (no one else's).
  auto evaluate = [this, label, counted = counted_, actor = trainer_->td3().actor()] {
    const ScopedSeconds timed(&eval_seconds_);
    episode::ActorPolicy policy(actor_shape_, actor.data(), eval_env_->spec());
    const uint64_t eval_seed = config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset());
    const episode::EvalResult eval = episode::EvaluatePolicy(
        *eval_env_, [&policy](const float* obs, float* action) { policy(obs, action); }, eval_seed,
        config_.eval().episodes());
    return EvalRow{label, counted, eval.return_mean, eval.return_std};
  };
  if (side_) {
    side_->Post([this, evaluate = std::move(evaluate)] {
      if (role_.stop_requested()) return;  // the run is over: nobody waits for this row
      const EvalRow row = evaluate();
      std::lock_guard<std::mutex> lock(mu_);
      side_evals_.push_back(row);
    });
    return;
  }
  const EvalRow row = evaluate();
  report->eval_steps().push_back(static_cast<uint64_t>(row.label));
  report->eval_counted_steps().push_back(static_cast<uint64_t>(row.counted));
  report->eval_return_mean().push_back(row.mean);
  report->eval_return_std().push_back(row.std);
}

void LearnerService::Impl::TakeSideEvals(msg::LearnerReport* report) {
  if (!side_) return;  // called after every async step: no lock without a side thread
  std::lock_guard<std::mutex> lock(mu_);
  for (const EvalRow& row : side_evals_) {
    report->eval_steps().push_back(static_cast<uint64_t>(row.label));
    report->eval_counted_steps().push_back(static_cast<uint64_t>(row.counted));
    report->eval_return_mean().push_back(row.mean);
    report->eval_return_std().push_back(row.std);
  }
  side_evals_.clear();
}

void LearnerService::Impl::MaybeEvaluate(msg::LearnerReport* report) {
  while (counted_ >= next_eval_ && next_eval_ <= budget_) {
    Measure(next_eval_, report);
    next_eval_ += config_.eval().interval_steps();
  }
}

bool LearnerService::Impl::OnStep(const float* obs, const float* action, float reward, const float* next_obs,
                                  bool terminated, bool rl) {
  ++counted_;
  if (!first_update_ && counted_ >= trainer_->start_steps()) first_update_ = Clock::now();
  if (counted_ == kill_at_step_) {
    spdlog::warn("test hook: killing this learner at j = {}", counted_);
    std::raise(SIGKILL);
  }
  if (!async_) {
    trainer_->Train(obs, action, reward, next_obs, terminated, rl, counted_);
    return counted_ < budget_;
  }
  trainer_->Store(obs, action, reward, next_obs, terminated, rl);
  if (counted_ >= trainer_->start_steps()) {
    update_credit_ += update_to_data_;
    for (; update_credit_ >= 1; update_credit_ -= 1) trainer_->Update();
  }
  return counted_ < budget_;
}

void LearnerService::Impl::RunAsync(msg::LearnerReport* report) {
  // A generation's elites (at most N) against one RL episode: about the reference runner's mix of data.
  const int elites_per_rl_step = std::max(1, config_.lcerl().population_size());
  SendProgress(report);
  while (counted_ < budget_ && !role_.stop_requested()) {
    episode::RunEpisode(
        *rl_env_, trainer_->rl_reset_rng(),
        [this](const float* obs, float* action) { trainer_->RlAction(counted_, obs, action); },
        [&](const episode::StepRecord& s) {
          OnStep(s.obs, s.action, s.reward, s.next_obs, s.terminated, /*rl=*/true);
          MaybeEvaluate(report);
          IngestArrived(elites_per_rl_step, report);
          ServeRequests();
          SendProgress(report);
          if ((counted_ & 255) == 0) PublishStatus();
          // Run control PAUSE: no more steps or updates until RESUME (the coordinator sends no new work).
          while (role_.paused() && !role_.stop_requested()) {
            ServeRequests();
            role_.SleepFor(std::chrono::milliseconds(20));
          }
          return counted_ < budget_ && !role_.stop_requested();
        });
    PublishActor();  // the coordinator's next parent
    SendProgress(report, /*force=*/true);
  }
}

void LearnerService::Impl::IngestArrived(int limit, msg::LearnerReport* report) {
  EliteInbox::Step step;
  std::unique_lock<std::mutex> lock(mu_);
  while (limit > 0 && counted_ < budget_) {
    const EliteInbox::Arrival arrival = elites_->TakeArrived(&step);
    if (arrival.kind == EliteInbox::Arrival::kNothing) break;
    if (arrival.kind == EliteInbox::Arrival::kCompleted) {
      report->completed_task_ids().push_back(arrival.task);
      report->completed_task_steps().push_back(static_cast<uint64_t>(arrival.steps));
      continue;
    }
    lock.unlock();
    OnStep(step.obs.data(), step.action.data(), step.reward, step.next_obs.data(), step.terminated, /*rl=*/false);
    MaybeEvaluate(report);
    --limit;
    lock.lock();
  }
}

void LearnerService::Impl::ServeRequests() {
  for (;;) {
    Request r;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (inbox_.empty() || std::holds_alternative<msg::LearnerCommand>(inbox_.front())) return;
      r = std::move(inbox_.front());
      inbox_.pop_front();
    }
    if (auto* s = std::get_if<msg::SgdChildRequest>(&r)) Answer(*s);
    else Answer(std::get<msg::StateSampleRequest>(r));
  }
}

void LearnerService::Impl::SendProgress(msg::LearnerReport* report, bool force) {
  TakeSideEvals(report);
  if (!force && report->eval_steps().empty() && report->completed_task_ids().empty()) return;
  msg::LearnerReport p = *report;
  p.command_id(0);
  FillCounters(&p);
  WriteRetrying(*reports_, p, role_);
  report->eval_steps().clear();
  report->eval_counted_steps().clear();
  report->eval_return_mean().clear();
  report->eval_return_std().clear();
  report->completed_task_ids().clear();
  report->completed_task_steps().clear();
}

void LearnerService::Impl::Execute(const msg::LearnerCommand& c) {
  msg::LearnerReport report;
  report.run_id(role_.run_id());
  report.command_id(c.command_id());
  const bool checkpoint = c.kind() == dds::learner_command::kCheckpoint;
  if (!checkpoint) MaybeEvaluate(&report);
  if (checkpoint) {
    if (Status s = SaveCheckpoint(c.checkpoint_sequence(), c.command_id() + 1); !s.ok()) {
      spdlog::error("checkpoint {}: {}", c.checkpoint_sequence(), s.ToString());
      report.error(s.ToString());
    }
  } else if (c.kind() == dds::learner_command::kRlEpisode && counted_ < budget_) {
    episode::RunEpisode(
        *rl_env_, trainer_->rl_reset_rng(),
        [this](const float* obs, float* action) { trainer_->RlAction(counted_, obs, action); },
        [&](const episode::StepRecord& s) {
          const bool more = OnStep(s.obs, s.action, s.reward, s.next_obs, s.terminated, /*rl=*/true);
          MaybeEvaluate(&report);
          if ((counted_ & 255) == 0) PublishStatus();
          return more;
        });
  } else if (c.kind() == dds::learner_command::kElites) {
    EliteInbox::Step step;
    for (uint64_t task : c.elite_task_ids()) {
      if (counted_ >= budget_) break;
      int64_t applied = 0;
      for (bool more = true; more;) {
        {
          std::unique_lock<std::mutex> lock(mu_);
          // Lockstep: transition k of this elite is applied only when it is here (workers may run ahead).
          const auto here = [&] { return elites_->steps(task) > applied || elites_->episode_ended(task); };
          cv_.wait_for(lock, std::chrono::milliseconds(200), here);
          if (role_.stop_requested()) return;
          if (!here()) continue;
          if (elites_->steps(task) <= applied) break;  // episode complete
          elites_->CopyStep(task, applied, &step);
        }
        ++applied;
        more = OnStep(step.obs.data(), step.action.data(), step.reward, step.next_obs.data(), step.terminated,
                      /*rl=*/false);
        MaybeEvaluate(&report);
        if ((counted_ & 255) == 0) PublishStatus();
      }
      report.elite_steps().push_back(static_cast<uint64_t>(applied));
    }
    std::lock_guard<std::mutex> lock(mu_);
    for (uint64_t task : c.elite_task_ids()) elites_->MarkApplied(task);
  } else if (c.kind() == dds::learner_command::kFitnessSteps) {
    // EVERY_STEP: the fitness episodes a generation ran count, one evaluation at a time, as in the reference
    // runner; the RL actor does not change meanwhile, so a row measured here is the one measured there.
    for (uint64_t steps : c.fitness_steps()) {
      counted_ += static_cast<int64_t>(steps);
      MaybeEvaluate(&report);
    }
  } else if (c.kind() == dds::learner_command::kRunAsync && async_) {
    RunAsync(&report);
  } else if (c.kind() == dds::learner_command::kFinish) {
    if (last_row_ != budget_) Measure(budget_, &report);
    last_status_ = Clock::time_point();  // the state at the budget reaches monitors and the metrics
    PublishStatus();
  }
  if (!checkpoint) PublishActor();  // a checkpoint changes nothing: the actor's version stays
  if (side_ && c.kind() == dds::learner_command::kFinish) side_->Drain();  // the curve's last points
  TakeSideEvals(&report);
  FillCounters(&report);
  WriteRetrying(*reports_, report, role_);
}

double LearnerService::Impl::RunSeconds() const {
  return run_start_ ? std::chrono::duration<double>(Clock::now() - *run_start_).count() : 0.0;
}

void LearnerService::Impl::FillCounters(msg::LearnerReport* report) {
  report->counted_steps(static_cast<uint64_t>(counted_));
  report->updates(static_cast<uint64_t>(trainer_->td3().updates()));
  report->actor_version(published_version_);
  report->update_seconds(trainer_->update_seconds());
  report->run_seconds(RunSeconds());
  report->update_phase_seconds(
      first_update_ ? std::chrono::duration<double>(Clock::now() - *first_update_).count() : 0.0);
  std::lock_guard<std::mutex> lock(mu_);
  report->duplicates_dropped(elites_->duplicates());
  report->transition_batches(transition_batches_);
  report->transitions_received(transitions_received_);
  report->transition_latency_p50_ms(transition_latency_.Percentile(0.5));
  report->transition_latency_p99_ms(transition_latency_.Percentile(0.99));
}

void LearnerService::Impl::Answer(const msg::SgdChildRequest& r) {
  Td3& td3 = trainer_->td3();
  SgdMutationOptions options = SgdMutationOptionsFromConfig(config_.lcerl());
  if (r.steps() > 0) options.steps = static_cast<int>(r.steps());
  dds::WireActor child{r.child_actor_id(), 0, std::string(dds::origin::kSgd), -1, actor_shape_, td3.actor()};
  if (trainer_->replay().size() == 0) return PublishChild(std::move(child), r.request_id());
  Rng rng = Rng::Stream(config_.seed(), "sgd-mutation", r.seed());
  if (!side_) {
    const ScopedSeconds timed(&sgd_seconds_);
    SgdMutate(actor_shape_, critic_shape_, td3.critic(0), trainer_->replay(), options, rng, &child.params, &td3.lanes());
    return PublishChild(std::move(child), r.request_id());
  }
  // The child of D, the critic and the actor as they are now (the same bits as the inline mutation at this
  // moment); the updates go on meanwhile.
  side_->Post([this, child = std::move(child), critic = td3.critic(0), options, request_id = r.request_id(),
               states = SampleSgdStates(trainer_->replay(), options, rng)]() mutable {
    if (role_.stop_requested()) return;  // the run is over: nobody waits for this child
    {
      const ScopedSeconds timed(&sgd_seconds_);
      SgdMutateOnStates(actor_shape_, critic_shape_, critic, states, options, &child.params);
    }
    PublishChild(std::move(child), request_id);
  });
}

void LearnerService::Impl::PublishChild(dds::WireActor child, uint64_t request_id) {
  msg::ActorWeights m = dds::ToMessage(role_.run_id(), child);
  m.request_id(request_id);
  WriteRetrying(*actors_, m, role_);
}

void LearnerService::Impl::Answer(const msg::StateSampleRequest& r) {
  Rng rng = Rng::Stream(config_.seed(), r.stream(), r.seed());
  const bool with_replacement = !r.without_replacement();
  const std::vector<float> states =
      r.source() == dds::state_source::kPersonal
          ? SampleStates(trainer_->personal(), r.count(), with_replacement, rng)
          : SampleStates(trainer_->replay(), r.count(), with_replacement, rng);
  msg::StateSampleReply m;
  m.run_id(role_.run_id());
  m.request_id(r.request_id());
  m.obs_dim(static_cast<uint32_t>(rl_env_->spec().obs_dim));
  m.count(static_cast<uint32_t>(states.size() / rl_env_->spec().obs_dim));
  m.states(states);
  WriteRetrying(*state_replies_, m, role_);
}

void LearnerService::Impl::PublishActor() {
  Td3& td3 = trainer_->td3();
  published_version_ = next_version_++;
  dds::WireActor actor{0, published_version_, std::string(dds::origin::kRl), -1, td3.actor_shape(), td3.actor()};
  msg::ActorWeights m = dds::ToMessage(role_.run_id(), actor);
  m.publish_time_ns(RealtimeNs());
  WriteRetrying(*weights_, m, role_);  // a lockstep coordinator waits for exactly this version
}

void LearnerService::Impl::PublishStatus() {
  const auto now = Clock::now();
  if (now - last_status_ < std::chrono::seconds(1)) return;
  const double dt = std::chrono::duration<double>(now - rate_since_).count();
  const int64_t updates = trainer_->td3().updates();
  msg::LearnerStatus s;
  s.run_id(role_.run_id());
  s.process_id(role_.process_id());
  s.updates(static_cast<uint64_t>(updates));
  s.env_steps(static_cast<uint64_t>(counted_));
  s.buffer_size(static_cast<uint64_t>(trainer_->replay().size()));
  s.actor_version(published_version_);
  s.updates_per_second(dt > 0 ? (updates - rate_updates_) / dt : 0);
  s.critic_loss(trainer_->last_critic_loss());
  s.mean_q(trainer_->last_mean_q());
  s.actor_loss(-trainer_->last_mean_q());
  const double run_seconds = RunSeconds();
  s.busy_fraction(run_seconds > 0 ? trainer_->update_seconds() / run_seconds : 0);
  {
    std::lock_guard<std::mutex> lock(mu_);
    s.transitions_rejected(rejected_);
  }
  status_->WriteBestEffort(s);
  last_status_ = rate_since_ = now;
  rate_updates_ = updates;
}

Status LearnerService::Impl::SaveCheckpoint(uint64_t sequence, uint64_t next_command) {
  LearnerServiceState state;
  std::vector<io::CheckpointBlob> blobs;
  trainer_->SaveTo(state.mutable_trainer(), &blobs);
  state.set_counted_steps(counted_);
  state.set_next_eval_step(next_eval_);
  state.set_last_row_step(last_row_);
  state.set_next_actor_version(next_version_);
  state.set_published_actor_version(published_version_);
  state.set_next_command_id(next_command);
  state.set_update_credit(update_credit_);
  state.set_run_seconds(RunSeconds());
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (uint64_t id : elites_->applied_tasks()) state.add_applied_task_ids(id);
    state.set_duplicates_dropped(elites_->duplicates());
    state.set_transitions_rejected(rejected_);
  }
  io::CheckpointHeader header;
  header.set_role("learner");
  header.set_sequence(sequence);
  header.set_counted_steps(counted_);
  header.set_config_text(config::DefiningConfigText(config_));
  const std::string dir = CheckpointDir();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create: " + ec.message());
  const auto start = Clock::now();
  if (Status s = io::WriteCheckpointFile(io::CheckpointPath(dir, "learner", sequence), header, state, blobs); !s.ok())
    return s;
  io::PruneCheckpoints(dir, "learner", 3);
  spdlog::info("checkpoint {} at j = {}: {} in {:.2f} s", sequence, counted_, io::CheckpointPath(dir, "learner", sequence),
               std::chrono::duration<double>(Clock::now() - start).count());
  return Status::OK();
}

Status LearnerService::Impl::LoadCheckpoint(uint64_t sequence, uint64_t command_id) {
  const std::string path = io::CheckpointPath(CheckpointDir(), "learner", sequence);
  LearnerServiceState state;
  auto contents = io::ReadCheckpointState(path, "learner", sequence, config::DefiningConfigText(config_), &state,
                                           config::NormalizeDefiningConfigText);
  if (!contents.ok()) return contents.status();
  if (state.next_command_id() != command_id)
    return Status::InvalidArgument(path + ": taken before command " + std::to_string(state.next_command_id()) +
                                   ", the coordinator resumes at " + std::to_string(command_id));
  if (Status s = trainer_->RestoreFrom(state.trainer(), *contents); !s.ok())
    return s.WithContext(path);
  counted_ = state.counted_steps();
  next_eval_ = state.next_eval_step();
  last_row_ = state.last_row_step();
  published_version_ = state.published_actor_version();
  next_version_ = state.published_actor_version();  // PublishActor() re-publishes this version
  update_credit_ = state.update_credit();
  run_start_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(state.run_seconds()));
  std::lock_guard<std::mutex> lock(mu_);
  elites_->Restore({state.applied_task_ids().begin(), state.applied_task_ids().end()}, state.duplicates_dropped());
  rejected_ = state.transitions_rejected();
  return Status::OK();
}

void LearnerService::Impl::Restore(const msg::LearnerCommand& c) {
  msg::LearnerReport report;
  report.run_id(role_.run_id());
  report.command_id(c.command_id());
  if (next_command_ != 1 || counted_ != 0) {
    report.error("RESTORE: this learner already ran " + std::to_string(counted_) + " steps");
  } else if (Status s = LoadCheckpoint(c.checkpoint_sequence(), c.command_id()); !s.ok()) {
    spdlog::error("restore of checkpoint {}: {}", c.checkpoint_sequence(), s.ToString());
    report.error(s.ToString());
  } else {
    next_command_ = c.command_id() + 1;
    spdlog::info("resumed from checkpoint {} at j = {} ({} updates)", c.checkpoint_sequence(), counted_,
                 trainer_->td3().updates());
    PublishActor();
  }
  if (!report.error().empty()) {  // stays fresh: a RESTORE of an older checkpoint may follow
    counted_ = 0;
    next_command_ = 1;
  }
  FillCounters(&report);
  WriteRetrying(*reports_, report, role_);
}

}  // namespace lcerl::learner
