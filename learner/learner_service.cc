#include "learner/learner_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <variant>
#include <vector>

#include "common/config/config.h"
#include "common/dds/actor_message.h"
#include "common/dds/open_endpoint.h"
#include "common/dds/vocabulary.h"
#include "common/io/checkpoint_file.h"
#include "common/util/latency.h"
#include "common/util/long_wait.h"
#include "learner/cpu_affinity.h"
#include "learner/elite_inbox.h"
#include "learner/learner_run.h"
#include "learner/learner_state.pb.h"

namespace lcerl::learner {
namespace {

using Clock = std::chrono::steady_clock;
constexpr char kRole[] = "learner";

// A reply to the coordinator: once its reader matched (or 10 s passed), written until accepted or stopping.
template <typename Writer, typename Msg>
bool WriteRetrying(Writer& writer, const Msg& m, const dds::RoleProcess& role) {
  writer.WaitForReaders(1, std::chrono::seconds(10));
  return writer.WriteRetrying(m, [&role] { return role.stop_requested(); });
}

}  // namespace

// The learner process: its DDS endpoints, the queue of commands and requests in arrival order, the elite
// transitions' exactly-once intake (elite_inbox.h), and what it publishes; the run itself is a LearnerRun.
class LearnerService::Impl {
 public:
  explicit Impl(dds::RoleProcess& role) : role_(role), config_(role.config()) {}
  Status Run();

 private:
  using Request = std::variant<msg::LearnerCommand, msg::SgdChildRequest, msg::StateSampleRequest>;
  Status CreateEndpoints();
  void Enqueue(Request r);
  void OnTransitions(const msg::TransitionBatch& b);
  void Execute(const msg::LearnerCommand& c);
  // Lockstep ELITES: transition k of task, once it is here (workers may run ahead).
  LearnerRun::Fetch WaitForEliteStep(uint64_t task, int64_t k, EliteInbox::Step* step);
  // Async: after each RL step, up to `limit` arrived elite transitions (lowest task id first; completed tasks go
  // into report), the queued requests, a progress report, and PAUSE held.
  void BetweenAsyncSteps(int limit, msg::LearnerReport* report);
  void ServeRequests();  // answers queued SGD-child and state-sample requests; commands stay queued
  // Whether command id + 1 waits in the inbox (async: the coordinator wants RUN_ASYNC to yield to it).
  bool CommandQueuedAfter(uint64_t id);
  // Sends report's measurements and completed tasks as a progress report (command_id 0), then clears them;
  // with nothing to send, only when forced (after each RL episode: the coordinator's j and gate).
  void SendProgress(msg::LearnerReport* report, bool force = false);
  void Answer(const msg::SgdChildRequest& r);
  void Answer(const msg::StateSampleRequest& r);
  void PublishActor();
  void PublishStatus(bool now = false);  // at most once a second unless now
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
  uint64_t next_command_ = 1;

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
  std::deque<Request> inbox_;           // bounded by the command topics' history (64 each)
  std::unique_ptr<EliteInbox> elites_;  // ELITE tasks' transitions, exactly once (made with the env)
  uint64_t rejected_ = 0;
  // In-run transport figures (under mu_): TransitionBatch delivery latency and volume.
  LatencyHistogram transition_latency_;
  uint64_t transition_batches_ = 0, transitions_received_ = 0;
  std::optional<Clock::time_point> run_start_;  // the first command's arrival: busy fraction's denominator
  Clock::time_point last_status_ = Clock::now(), rate_since_ = Clock::now();
  int64_t rate_updates_ = 0;
  static constexpr size_t kMaxPendingTasks = config::kLearnerEliteInbox;
  // Declared last: destroyed first, so that its side thread's last jobs still find the writers they publish on.
  std::unique_ptr<LearnerRun> run_;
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

Status LearnerService::Impl::CreateEndpoints() {
  auto& part = role_.participant();
  const std::string& run = role_.run_id();
  auto writer = [&part](auto& member, dds::TopicId topic) { return dds::OpenWriter(part, topic, &member); };
  auto reader = [&part, &run](auto& member, dds::TopicId topic, auto on_sample) {
    return dds::OpenReader(part, topic, run, on_sample, &member);
  };
  for (Status s : {writer(weights_, dds::TopicId::kWeights), writer(actors_, dds::TopicId::kActors),
                   writer(state_replies_, dds::TopicId::kStateReplies), writer(reports_, dds::TopicId::kLearnerReports),
                   writer(status_, dds::TopicId::kLearnerStatus)})
    if (!s.ok()) return s;
  for (Status s : {
           reader(commands_, dds::TopicId::kLearnerCommands, [this](const msg::LearnerCommand& m) { Enqueue(m); }),
           reader(sgd_requests_, dds::TopicId::kSgdRequests, [this](const msg::SgdChildRequest& m) { Enqueue(m); }),
           reader(state_requests_, dds::TopicId::kStateRequests,
                  [this](const msg::StateSampleRequest& m) { Enqueue(m); }),
           reader(transitions_, dds::TopicId::kTransitions,
                  [this](const msg::TransitionBatch& m) { OnTransitions(m); }),
       })
    if (!s.ok()) return s;
  return Status::OK();
}

Status LearnerService::Impl::Run() {
  if (!config::ServiceRuns(config_.algorithm()))
    return Status::InvalidArgument("the service runs LCERL and ERL configs; " +
                                   config::Algorithm_Name(config_.algorithm()) + " runs in the reference runner");
  if (config_.service().mode() == config::ASYNC && config_.algorithm() != config::LCERL)
    return Status::InvalidArgument(config::Algorithm_Name(config_.algorithm()) + " needs service.mode LOCKSTEP "
                                   "(async mode runs LCERL only)");
  // Before the trainer exists: its TD3 lanes pin this thread to one CPU, and threads inherit their creator's CPUs.
  const std::vector<int> allowed_cpus = AllowedCpus();
  auto run = LearnerRun::Create(config_, {[this] { return role_.stop_requested(); }, [this] { PublishStatus(); }});
  if (!run.ok()) return run.status();
  run_ = std::move(*run);
  elites_ = std::make_unique<EliteInbox>(run_->spec().obs_dim, run_->spec().action_dim, kMaxPendingTasks);
  if (Status s = CreateEndpoints(); !s.ok()) return s;
  run_->PlaceThreads(allowed_cpus);
  PublishActor();  // version 0: the initial actor, for late joiners and monitors
  spdlog::info("learner ready: {} (obs {}, act {}), budget {} counted steps", config_.task().name(),
               run_->spec().obs_dim, run_->spec().action_dim, run_->budget());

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
  const bool beside = run_->has_side_thread();
  run_->StopSideThread();  // after its last jobs: the figures below are final
  const double run_seconds = RunSeconds();
  const RlTrainer& trainer = run_->trainer();
  spdlog::info("stopped at {} counted steps, {} updates; {:.1f} s of {:.1f} s in updates ({:.1f} % busy), {:.1f} s "
               "in learning-curve evaluations, {:.1f} s making SGD children{}",
               run_->counted(), run_->trainer().td3().updates(), trainer.update_seconds(), run_seconds,
               run_seconds > 0 ? 100 * trainer.update_seconds() / run_seconds : 0.0, run_->eval_seconds(),
               run_->sgd_seconds(), beside ? " (both on the side thread, beside the updates)" : "");
  return Status::OK();
}

LearnerRun::Fetch LearnerService::Impl::WaitForEliteStep(uint64_t task, int64_t k, EliteInbox::Step* step) {
  std::unique_lock<std::mutex> lock(mu_);
  const auto here = [&] { return elites_->steps(task) > k || elites_->episode_ended(task); };
  LongWait wait(config_.service().wait_warning_seconds());
  for (;;) {
    cv_.wait_for(lock, std::chrono::milliseconds(200), here);
    if (role_.stop_requested()) return LearnerRun::Fetch::kStopped;
    if (here()) break;
    const int64_t arrived = elites_->steps(task);
    lock.unlock();  // no DDS call under mu_: the readers' callbacks take it
    wait.Tick([&] {
      return fmt::format("step {} of elite task {}'s transitions ({} arrived; {} worker writer(s) of {} matched){}", k,
                         task, arrived, transitions_->matched_writers(), transitions_->info().name,
                         role_.UnmatchedPeerHint());
    });
    lock.lock();
  }
  if (elites_->steps(task) <= k) return LearnerRun::Fetch::kEnded;  // episode complete
  elites_->CopyStep(task, k, step);
  return LearnerRun::Fetch::kStep;
}

void LearnerService::Impl::BetweenAsyncSteps(int limit, msg::LearnerReport* report) {
  EliteInbox::Step step;
  {
    std::unique_lock<std::mutex> lock(mu_);
    while (limit > 0 && run_->counted() < run_->budget()) {
      const EliteInbox::Arrival arrival = elites_->TakeArrived(&step);
      if (arrival.kind == EliteInbox::Arrival::kNothing) break;
      if (arrival.kind == EliteInbox::Arrival::kCompleted) {
        report->completed_task_ids().push_back(arrival.task);
        report->completed_task_steps().push_back(static_cast<uint64_t>(arrival.steps));
        continue;
      }
      lock.unlock();
      run_->ApplyArrived(step, report);
      --limit;
      lock.lock();
    }
  }
  ServeRequests();
  SendProgress(report);
  // Run control PAUSE: no more steps or updates until RESUME (the coordinator sends no new work).
  while (role_.paused() && !role_.stop_requested()) {
    ServeRequests();
    role_.SleepFor(std::chrono::milliseconds(20));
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

bool LearnerService::Impl::CommandQueuedAfter(uint64_t id) {
  std::lock_guard<std::mutex> lock(mu_);
  return std::any_of(inbox_.begin(), inbox_.end(), [id](const Request& r) {
    const auto* c = std::get_if<msg::LearnerCommand>(&r);
    return c != nullptr && c->command_id() == id + 1;
  });
}

void LearnerService::Impl::SendProgress(msg::LearnerReport* report, bool force) {
  run_->TakeSideEvals(report);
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
  const std::string& kind = c.kind();
  if (kind == dds::learner_command::kCheckpoint) {
    if (Status s = SaveCheckpoint(c.checkpoint_sequence(), c.command_id() + 1); !s.ok()) {
      spdlog::error("checkpoint {}: {}", c.checkpoint_sequence(), s.ToString());
      report.error(s.ToString());
    }
  } else {
    run_->MaybeEvaluate(&report);
    if (kind == dds::learner_command::kRlEpisode) {
      run_->RlEpisode(&report);
    } else if (kind == dds::learner_command::kElites) {
      const bool complete = run_->ApplyElites(
          c.elite_task_ids(),
          [this](uint64_t task, int64_t k, EliteInbox::Step* step) { return WaitForEliteStep(task, k, step); },
          &report);
      if (!complete) return;  // stopping: nobody waits for the answer
      std::lock_guard<std::mutex> lock(mu_);
      for (uint64_t task : c.elite_task_ids()) elites_->MarkApplied(task);
    } else if (kind == dds::learner_command::kFitnessSteps) {
      run_->CountFitness(c.fitness_steps(), &report);
    } else if (kind == dds::learner_command::kRunAsync && config_.service().mode() == config::ASYNC) {
      // A generation's elites (at most N) against one RL episode: about the reference runner's mix of data.
      const int elites_per_rl_step = std::max(1, config_.lcerl().population_size());
      SendProgress(&report);
      run_->RunAsync(
          &report, [&](msg::LearnerReport* r) { BetweenAsyncSteps(elites_per_rl_step, r); },
          [&](msg::LearnerReport* r) {
            PublishActor();  // the coordinator's next parent
            SendProgress(r, /*force=*/true);
          },
          [&] { return CommandQueuedAfter(c.command_id()); });
    } else if (kind == dds::learner_command::kFinish) {
      run_->Finish(&report);
      PublishStatus(/*now=*/true);  // the state at the budget reaches monitors and the metrics
    }
    if (const Status& health = run_->trainer().health(); !health.ok()) {
      // Non-finite weights would be dropped by every reader as malformed: say why instead, and stop here.
      const Status diverged = health.WithContext("learner, j = " + std::to_string(run_->counted()));
      spdlog::error("{}", diverged.ToString());
      report.error(diverged.ToString());
    } else {
      PublishActor();  // a checkpoint changes nothing: the actor's version stays
    }
  }
  run_->TakeSideEvals(&report);
  FillCounters(&report);
  WriteRetrying(*reports_, report, role_);
}

double LearnerService::Impl::RunSeconds() const {
  return run_start_ ? std::chrono::duration<double>(Clock::now() - *run_start_).count() : 0.0;
}

void LearnerService::Impl::FillCounters(msg::LearnerReport* report) {
  report->counted_steps(static_cast<uint64_t>(run_->counted()));
  report->updates(static_cast<uint64_t>(run_->trainer().td3().updates()));
  report->actor_version(run_->published_version());
  report->update_seconds(run_->trainer().update_seconds());
  report->run_seconds(RunSeconds());
  report->update_phase_seconds(run_->update_phase_seconds());
  std::lock_guard<std::mutex> lock(mu_);
  report->duplicates_dropped(elites_->duplicates());
  report->transition_batches(transition_batches_);
  report->transitions_received(transitions_received_);
  report->transition_latency_p50_ms(transition_latency_.Percentile(0.5));
  report->transition_latency_p99_ms(transition_latency_.Percentile(0.99));
}

void LearnerService::Impl::Answer(const msg::SgdChildRequest& r) {
  run_->MakeSgdChild(r, [this, request_id = r.request_id()](dds::WireActor child) {
    msg::ActorWeights m = dds::ToMessage(role_.run_id(), child);
    m.request_id(request_id);
    WriteRetrying(*actors_, m, role_);
  });
}

void LearnerService::Impl::Answer(const msg::StateSampleRequest& r) {
  const std::vector<float> states = run_->SampleStates(r);
  const int obs_dim = run_->spec().obs_dim;
  msg::StateSampleReply m;
  m.run_id(role_.run_id());
  m.request_id(r.request_id());
  m.obs_dim(static_cast<uint32_t>(obs_dim));
  m.count(static_cast<uint32_t>(states.size() / obs_dim));
  m.states(states);
  WriteRetrying(*state_replies_, m, role_);
}

void LearnerService::Impl::PublishActor() {
  Td3& td3 = run_->trainer().td3();
  dds::WireActor actor{0, run_->NextVersion(), std::string(dds::origin::kRl), -1, td3.actor_shape(), td3.actor()};
  msg::ActorWeights m = dds::ToMessage(role_.run_id(), actor);
  m.publish_time_ns(RealtimeNs());
  WriteRetrying(*weights_, m, role_);  // a lockstep coordinator waits for exactly this version
}

void LearnerService::Impl::PublishStatus(bool now) {
  const auto t = Clock::now();
  if (!now && t - last_status_ < std::chrono::seconds(1)) return;
  const double dt = std::chrono::duration<double>(t - rate_since_).count();
  const RlTrainer& trainer = run_->trainer();
  const int64_t updates = run_->trainer().td3().updates();
  msg::LearnerStatus s;
  s.run_id(role_.run_id());
  s.process_id(role_.process_id());
  s.updates(static_cast<uint64_t>(updates));
  s.env_steps(static_cast<uint64_t>(trainer.stored_transitions()));
  s.buffer_size(static_cast<uint64_t>(trainer.replay().size()));
  s.actor_version(run_->published_version());
  s.updates_per_second(dt > 0 ? (updates - rate_updates_) / dt : 0);
  s.critic_loss(trainer.last_critic_loss());
  s.mean_q(trainer.last_mean_q());
  s.actor_loss(-trainer.last_mean_q());
  const double run_seconds = RunSeconds();
  s.busy_fraction(run_seconds > 0 ? trainer.update_seconds() / run_seconds : 0);
  {
    std::lock_guard<std::mutex> lock(mu_);
    s.transitions_rejected(rejected_);
  }
  status_->WriteBestEffort(s);
  last_status_ = rate_since_ = t;
  rate_updates_ = updates;
}

Status LearnerService::Impl::SaveCheckpoint(uint64_t sequence, uint64_t next_command) {
  LearnerServiceState state;
  std::vector<io::CheckpointBlob> blobs;
  run_->SaveTo(&state, &blobs);
  state.set_next_command_id(next_command);
  state.set_run_seconds(RunSeconds());
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (uint64_t id : elites_->applied_tasks()) state.add_applied_task_ids(id);
    state.set_duplicates_dropped(elites_->duplicates());
    state.set_transitions_rejected(rejected_);
  }
  const io::CheckpointId id{CheckpointDir(), kRole, sequence, run_->counted(), config::DefiningConfigText(config_)};
  const auto start = Clock::now();
  // Three kept: the coordinator writes its own after this one, so if it dies in between, the two it may resume
  // from are this role's second and third newest.
  if (Status s = io::SaveCheckpoint(id, state, blobs, /*keep=*/3); !s.ok()) return s;
  spdlog::info("checkpoint {} at j = {}: {} in {:.2f} s", sequence, run_->counted(),
               io::CheckpointPath(id.dir, kRole, sequence), std::chrono::duration<double>(Clock::now() - start).count());
  return Status::OK();
}

Status LearnerService::Impl::LoadCheckpoint(uint64_t sequence, uint64_t command_id) {
  const std::string path = io::CheckpointPath(CheckpointDir(), kRole, sequence);
  LearnerServiceState state;
  auto contents = io::ReadCheckpointState(path, kRole, sequence, config::DefiningConfigText(config_), &state,
                                           config::NormalizeDefiningConfigText);
  if (!contents.ok()) return contents.status();
  if (state.next_command_id() != command_id)
    return Status::InvalidArgument(path + ": taken before command " + std::to_string(state.next_command_id()) +
                                   ", the coordinator resumes at " + std::to_string(command_id));
  if (Status s = run_->RestoreFrom(state, *contents); !s.ok()) return s.WithContext(path);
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
  if (next_command_ != 1 || !run_->fresh()) {
    report.error("RESTORE: this learner already ran " + std::to_string(run_->counted()) + " steps");
  } else if (Status s = LoadCheckpoint(c.checkpoint_sequence(), c.command_id()); !s.ok()) {
    spdlog::error("restore of checkpoint {}: {}", c.checkpoint_sequence(), s.ToString());
    report.error(s.ToString());
  } else {
    next_command_ = c.command_id() + 1;
    spdlog::info("resumed from checkpoint {} at j = {} ({} updates)", c.checkpoint_sequence(), run_->counted(),
                 run_->trainer().td3().updates());
    PublishActor();
  }
  if (!report.error().empty()) {  // stays fresh: a RESTORE of an older checkpoint may follow
    run_->Reset();
    next_command_ = 1;
  }
  FillCounters(&report);
  WriteRetrying(*reports_, report, role_);
}

}  // namespace lcerl::learner
