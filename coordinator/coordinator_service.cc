#include "coordinator/coordinator_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "common/config/config.h"
#include "common/dds/vocabulary.h"
#include "common/io/checkpoint_file.h"
#include "common/nn/flat_params.h"
#include "common/nn/mlp_shape.h"
#include "common/util/long_wait.h"
#include "common/util/test_hooks.h"
#include "common/util/text.h"
#include "coordinator/archive.h"
#include "coordinator/coordinator_link.h"
#include "coordinator/coordinator_state.pb.h"
#include "coordinator/erl_driver.h"
#include "coordinator/lcerl_driver.h"
#include "coordinator/run_metrics.h"
#include "coordinator/service_ports.h"
#include "coordinator/service_report.h"

namespace lcerl::coordinator {
namespace {

using Clock = std::chrono::steady_clock;
constexpr char kRole[] = "coordinator";

TaskScheduler::Options SchedulerOptions(const config::ServiceConfig& service) {
  TaskScheduler::Options o;
  o.tasks_per_worker = service.tasks_per_worker();
  o.lease_seconds = service.worker_lease_seconds();
  o.task_timeout_seconds = service.task_timeout_seconds();
  o.reachability_wait_seconds = service.reachability_wait_seconds();
  return o;
}

// What a checkpoint's CRC cannot say: whether its counts and actors make sense for this run. Checked before the
// learner is asked to restore its side, so that a checkpoint that fails is passed over for the one before.
Status CheckCoordinatorState(const CoordinatorState& state, const config::RunConfig& config) {
  const ServiceCounts& c = state.counts();
  const int64_t budget = config.budget().counted_steps();
  if (c.counted_steps() < 0 || c.counted_steps() > budget)
    return Status::Corruption("j = " + std::to_string(c.counted_steps()) + " is outside [0, " + std::to_string(budget) +
                              "]");
  if (c.fitness_steps() < 0) return Status::Corruption("fitness steps " + std::to_string(c.fitness_steps()) + " < 0");
  if (c.next_task_id() < 1 || c.next_request_id() < 1 || c.next_command_id() < 1)
    return Status::Corruption("next ids (task " + std::to_string(c.next_task_id()) + ", request " +
                              std::to_string(c.next_request_id()) + ", command " + std::to_string(c.next_command_id()) +
                              ") must be >= 1");
  if (c.elite_transitions_applied() < 0 || c.elite_transitions_applied() > c.elite_transitions_expected())
    return Status::Corruption("elite transitions applied " + std::to_string(c.elite_transitions_applied()) +
                              " of " + std::to_string(c.elite_transitions_expected()) + " expected");
  if (!std::isfinite(state.wall_seconds()) || state.wall_seconds() < 0)
    return Status::Corruption("wall seconds " + NumberText(state.wall_seconds()));
  const bool erl = config.algorithm() == config::ERL;
  if (erl ? !state.has_erl_driver() : !state.has_driver())
    return Status::Corruption(erl ? "no ERL population state in a checkpoint of an ERL run"
                                  : "no Algorithm 1 state (a checkpoint of an older lcerl, or of another algorithm)");
  nn::MlpShape shape;
  if (!state.actor_layer_sizes().empty()) {
    shape.sizes.assign(state.actor_layer_sizes().begin(), state.actor_layer_sizes().end());
    shape.output = nn::OutputActivation::kTanhScaled;
    shape.max_action = state.actor_max_action();
    if (Status s = shape.Validate(); !s.ok()) return Status::Corruption("actor shape: " + s.message());
  } else if (erl || state.driver().archive_size() > 0 || state.driver().last_elites_size() > 0) {
    return Status::Corruption("actors in the driver's state but no actor shape");
  }
  const size_t actor_size = shape.sizes.empty() ? 0 : static_cast<size_t>(nn::ParamCount(shape));
  if (erl) return ErlDriver::CheckState(state.erl_driver(), ErlOptionsFromConfig(config.erl()), actor_size);
  return LcerlDriver::CheckState(state.driver(), config.lcerl(), actor_size);
}

// What the start line says of the algorithm's schedule.
std::string ScheduleText(const config::RunConfig& config, const LcerlDriver* lcerl) {
  if (lcerl) return "EA from j = " + std::to_string(lcerl->gate().late_start_step());
  return "ERL population " + std::to_string(config.erl().population_size()) + " x " +
         std::to_string(config.erl().episodes_per_actor()) + " episodes";
}

}  // namespace

// The coordinator process: its link (coordinator_link.h), the algorithm's driver (LCERL: lcerl_driver.h; ERL:
// erl_driver.h) over the service's ports (service_ports.h), and what belongs to the run as a whole: its files, status heartbeat, checkpoints and the
// STOP at the end.
class CoordinatorService::Impl {
 public:
  Impl(dds::RoleProcess& role, const CoordinatorOptions& options)
      : role_(role), options_(options), config_(role.config()) {}
  Status Run();

 private:
  Status Setup();
  // Between two RL episodes (async: two turns of Algorithm 1's loop): a checkpoint when one is due; the test
  // hook's SIGKILL.
  Status BetweenEpisodes();
  // Checkpoints: due at every checkpoint.interval_steps and on a CHECKPOINT request; Checkpoint() takes one (a
  // failed write is logged and the run goes on; async: the learner stops for it at the end of an RL episode,
  // and goes on after); SaveState() writes both roles' parts once the learner wrote its own; Resume() finds the
  // newest usable one and restores it.
  bool CheckpointDue();
  Status Checkpoint();
  void SaveState(uint64_t sequence, const msg::LearnerReport& report);
  Status Resume();
  std::string CheckpointDir() const { return config_.output_dir() + "/checkpoints"; }
  void PublishStatus(bool now = false);  // at most once a second unless now
  Status WriteServiceJson();

  dds::RoleProcess& role_;
  const CoordinatorOptions options_;
  const config::RunConfig& config_;
  uint64_t checkpoint_sequence_ = 0;
  // Test hook (LCERL_TEST_COORDINATOR_KILL_AT_STEP=j): SIGKILL itself before the first RL episode from j on.
  int64_t kill_at_step_ = -1;
  Clock::time_point last_status_;
  // In this order, each using the ones before it (and destroyed after those that use it).
  ServiceMetrics metrics_;  // every role's metrics
  std::unique_ptr<CoordinatorLink> link_;
  std::unique_ptr<ServicePorts> ports_;
  // One of the two, by the config's algorithm; driver_ is it.
  std::unique_ptr<LcerlDriver> lcerl_driver_;
  std::unique_ptr<ErlDriver> erl_driver_;
  Driver* driver_ = nullptr;
};

CoordinatorService::CoordinatorService(dds::RoleProcess& role, const CoordinatorOptions& options)
    : impl_(std::make_unique<Impl>(role, options)) {}
CoordinatorService::~CoordinatorService() = default;
Status CoordinatorService::Run() { return impl_->Run(); }

Status CoordinatorService::Impl::Setup() {
  auto link = CoordinatorLink::Create(role_, SchedulerOptions(config_.service()), &metrics_);
  if (!link.ok()) return link.status();
  link_ = std::move(*link);
  link_->SetIdleHook([this] { PublishStatus(); });
  ports_ = std::make_unique<ServicePorts>(role_, link_.get(), &metrics_, [this] { return BetweenEpisodes(); });
  if (config_.algorithm() == config::ERL) {
    erl_driver_ = std::make_unique<ErlDriver>(config_, ErlOptionsFromConfig(config_.erl()), config_.output_dir(),
                                              ports_.get());
    driver_ = erl_driver_.get();
  } else {
    lcerl_driver_ = std::make_unique<LcerlDriver>(config_, config_.output_dir(), ports_.get());
    driver_ = lcerl_driver_.get();
  }
  ports_->set_driver(driver_);
  const std::string& out_dir = config_.output_dir();
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::IOError(out_dir + ": cannot create directory: " + ec.message());
  // Resumed, the metrics open once the checkpoint is chosen (Resume), cut back to its step.
  if (!options_.resume) metrics_.Open(out_dir, config_.service().worker_lease_seconds());
  {
    std::ofstream text(out_dir + "/config.pbtxt", std::ios::trunc);
    text << config::EffectiveConfigText(config_);
    if (!text) return Status::IOError(out_dir + "/config.pbtxt: cannot write");
  }
  // Resumed, the files are reopened at the checkpoint's lengths.
  return options_.resume ? Status::OK() : ports_->CreateRunFiles();
}

Status CoordinatorService::Impl::Run() {
  if (!config::ServiceRuns(config_.algorithm()))
    return Status::InvalidArgument("the service runs LCERL and ERL configs; " +
                                   config::Algorithm_Name(config_.algorithm()) + " runs in the reference runner");
  const bool async = config_.service().mode() == config::ASYNC;
  if (async && config_.algorithm() != config::LCERL)
    return Status::InvalidArgument(config::Algorithm_Name(config_.algorithm()) + " needs service.mode LOCKSTEP "
                                   "(async mode runs LCERL only)");
  if (async && config_.budget().counting() == config::EVERY_STEP)
    return Status::InvalidArgument("budget.counting EVERY_STEP needs service.mode LOCKSTEP (async mode counts "
                                   "PAPER_LITERAL only)");
  kill_at_step_ = TestHookStep("LCERL_TEST_COORDINATOR_KILL_AT_STEP");
  if (Status s = Setup(); !s.ok()) return s;
  spdlog::info("waiting for the learner and a worker");
  LongWait peers(config_.service().wait_warning_seconds());
  if (Status s = link_->Await([&] {
        const std::string missing = link_->PeersMissing();
        peers.Tick([&] { return missing + role_.UnmatchedPeerHint(); });
        return missing.empty();
      });
      !s.ok())
    return s;
  ports_->Start();
  const int64_t interval = config_.checkpoint().interval_steps();
  ports_->counts().set_next_checkpoint_step(interval > 0 ? interval : -1);
  if (options_.resume)
    if (Status s = Resume(); !s.ok()) return s;
  // ERL makes its first population before it asks for an RL actor: it needs the actors' shape first.
  if (erl_driver_)
    if (Status s = ports_->LearnActorShape(); !s.ok()) return s;
  spdlog::info("run {}: {} {} counted steps, {} ({})", role_.run_id(), config::Algorithm_Name(config_.algorithm()),
               config_.budget().counted_steps(), ScheduleText(config_, lcerl_driver_.get()),
               async ? "async" : "lockstep");
  // Async: the learner trains on whatever has arrived while generations run back to back once the gate is open;
  // it reports the budget reached in answer to RUN_ASYNC.
  if (async) ports_->StartAsync();
  if (Status s = driver_->Run(); !s.ok()) return s;

  if (Status s = WriteServiceJson(); !s.ok()) return s;
  ports_->set_phase("done");
  PublishStatus(/*now=*/true);
  const io::OutputRecord& out = driver_->output();
  spdlog::info("done in {:.1f} s: {} generations, {} counted / {} total env steps, output {} (rl {:.1f})",
               out.wall_seconds, out.generations, out.counted_steps, out.total_env_steps, out.output,
               out.rl_return_mean);
  msg::RunControl stop;
  stop.run_id(role_.run_id());
  stop.command_id(1);
  stop.command(std::string(dds::control::kStop));
  stop.issuer("coordinator " + role_.process_id());
  // The launcher also stops the roles when this process exits, so a STOP not delivered is only logged.
  if (!link_->Control(stop, std::chrono::seconds(2))) spdlog::warn("run control STOP not acknowledged by every role");
  return Status::OK();
}

Status CoordinatorService::Impl::BetweenEpisodes() {
  // The kill first: a resumed run then always has work to redo since its checkpoint.
  if (kill_at_step_ >= 0 && ports_->counted() >= kill_at_step_) {
    spdlog::warn("test hook: killing this coordinator at j = {}", ports_->counted());
    std::raise(SIGKILL);
  }
  if (CheckpointDue())
    if (Status s = Checkpoint(); !s.ok()) return s;
  return Status::OK();
}

void CoordinatorService::Impl::PublishStatus(bool now) {
  const auto t = Clock::now();
  if (!now && t - last_status_ < std::chrono::seconds(1)) return;
  last_status_ = t;
  msg::CoordinatorStatus s;
  s.run_id(role_.run_id());
  s.process_id(role_.process_id());
  s.phase(role_.paused() ? "paused" : std::string(ports_->phase()));  // paused wherever the run is held
  const StepCounts counts = ports_->Counts();
  s.counted_steps(static_cast<uint64_t>(counts.counted_steps));
  s.total_env_steps(static_cast<uint64_t>(counts.total_env_steps));
  s.budget_steps(static_cast<uint64_t>(config_.budget().counted_steps()));
  s.generation(static_cast<uint32_t>(driver_->generation()));
  if (lcerl_driver_ && !lcerl_driver_->archive().empty()) {
    const Archive& archive = lcerl_driver_->archive();
    s.archive_size(static_cast<uint32_t>(archive.size()));
    double lo = archive.entries()[0].fitness, hi = lo, sum = 0;
    for (const ArchiveEntry& e : archive.entries()) lo = std::min(lo, e.fitness), hi = std::max(hi, e.fitness), sum += e.fitness;
    s.archive_min_fitness(lo);
    s.archive_max_fitness(hi);
    s.archive_mean_fitness(sum / archive.size());
    s.best_fitness(hi);
  } else if (erl_driver_ && driver_->best_archive().id >= 0) {
    s.best_fitness(driver_->best_archive().fitness);  // the last generation's champion (ERL keeps no archive)
  }
  s.last_eval_return(ports_->last_rl_return());
  const int alive = link_->alive_workers();
  s.workers_alive(static_cast<uint32_t>(alive));
  metrics_.Workers(counts.counted_steps, alive);
  link_->Publish(s);
}

Status CoordinatorService::Impl::WriteServiceJson() {
  ServiceReport r;
  const msg::LearnerReport& l = ports_->final_report();
  r.mode = config::ServiceMode_Name(config_.service().mode());
  r.budget_steps = config_.budget().counted_steps();
  r.learner_counted_steps = static_cast<int64_t>(l.counted_steps());
  r.learner_updates = static_cast<int64_t>(l.updates());
  r.duplicates_dropped = static_cast<int64_t>(l.duplicates_dropped());
  r.learner_update_seconds = l.update_seconds();
  r.learner_run_seconds = l.run_seconds();
  r.learner_update_phase_seconds = l.update_phase_seconds();
  r.transition_batches = static_cast<int64_t>(l.transition_batches());
  r.transitions_received = static_cast<int64_t>(l.transitions_received());
  r.transition_latency_p50_ms = l.transition_latency_p50_ms();
  r.transition_latency_p99_ms = l.transition_latency_p99_ms();
  r.elite_transitions_expected = ports_->counts().elite_transitions_expected();
  r.elite_transitions_applied = ports_->counts().elite_transitions_applied();
  link_->FillDelivery(&r);
  return WriteTextFileAtomically(config_.output_dir() + "/service.json", ServiceReportJson(r));
}

bool CoordinatorService::Impl::CheckpointDue() {
  const int64_t next = ports_->counts().next_checkpoint_step();
  return (next > 0 && ports_->counted() >= next) ||
         role_.checkpoint_requests() > ports_->counts().checkpoint_requests_seen();
}

Status CoordinatorService::Impl::Checkpoint() {
  // Quiescent point: the rows still waiting for a best-archive measurement are completed first, so the
  // checkpoint holds no task in flight. Async: the elites sent are all applied first, too.
  const bool async = config_.service().mode() == config::ASYNC;
  if (Status s = ports_->FlushCurve(); !s.ok()) return s;
  if (async)
    if (Status s = ports_->AwaitElitesApplied(); !s.ok()) return s;
  ServiceCounts& counts = ports_->counts();
  counts.set_checkpoint_requests_seen(role_.checkpoint_requests());
  const uint64_t sequence = ++checkpoint_sequence_;
  msg::LearnerReport report;
  if (Status s = ports_->Command(dds::learner_command::kCheckpoint, {}, &report, sequence); !s.ok()) return s;
  if (async) {
    // The learner ended RUN_ASYNC at an RL episode's end to take the checkpoint: its last rows, then the rows
    // they make due, before the state is saved; RUN_ASYNC again after.
    if (Status s = ports_->EndAsyncSegment(/*yield_asked=*/true); !s.ok()) return s;
    if (Status s = ports_->FlushCurve(); !s.ok()) return s;
  }
  const int64_t interval = config_.checkpoint().interval_steps();
  if (interval > 0) counts.set_next_checkpoint_step((ports_->counted() / interval + 1) * interval);
  SaveState(sequence, report);
  if (async) ports_->StartAsync();
  return Status::OK();
}

void CoordinatorService::Impl::SaveState(uint64_t sequence, const msg::LearnerReport& report) {
  if (!report.error().empty()) {
    spdlog::error("checkpoint {} not taken: the learner failed: {}", sequence, report.error());
    return;
  }
  CoordinatorState state;
  if (erl_driver_) erl_driver_->SaveTo(state.mutable_erl_driver());
  else lcerl_driver_->SaveTo(state.mutable_driver());
  const TaskScheduler::Counters scheduling = link_->counters();
  state.set_tasks_reissued(scheduling.tasks_reissued);
  state.set_workers_lost(scheduling.workers_lost);
  state.set_assignments_lost(scheduling.assignments_lost);
  state.set_tasks_timed_out(scheduling.tasks_timed_out);
  state.set_results_refused(scheduling.results_refused);
  const io::CheckpointId id{CheckpointDir(), kRole, sequence, ports_->counted(), config::DefiningConfigText(config_)};
  Status s = ports_->SaveTo(&state);
  if (s.ok()) s = io::SaveCheckpoint(id, state, {}, /*keep=*/2);
  if (!s.ok()) {
    spdlog::error("checkpoint {} not taken: {}", sequence, s.ToString());
    return;
  }
  spdlog::info("checkpoint {} at j = {}, generation {}: {}", sequence, ports_->counted(), driver_->generation(),
               io::CheckpointPath(id.dir, kRole, sequence));
}

Status CoordinatorService::Impl::Resume() {
  const std::string dir = CheckpointDir();
  std::vector<uint64_t> sequences = io::ListCheckpoints(dir, kRole);
  if (sequences.empty()) return Status::NotFound(dir + ": no coordinator checkpoint to resume from");
  const std::string config_text = config::DefiningConfigText(config_);
  for (auto it = sequences.rbegin(); it != sequences.rend(); ++it) {
    const std::string path = io::CheckpointPath(dir, kRole, *it);
    CoordinatorState state;
    if (auto read = io::ReadCheckpointState(path, kRole, *it, config_text, &state,
                                              config::NormalizeDefiningConfigText); !read.ok()) {
      spdlog::error("{}; trying the previous checkpoint", read.status().ToString());
      continue;
    }
    if (!state.has_counts()) {
      spdlog::error("{}: a checkpoint of an older lcerl (no service counts); trying the previous checkpoint", path);
      continue;
    }
    if (Status c = CheckCoordinatorState(state, config_); !c.ok()) {
      spdlog::error("{}: {}; trying the previous checkpoint", path, c.message());
      continue;
    }
    ports_->counts().set_next_command_id(state.counts().next_command_id());
    msg::LearnerReport report;
    if (Status c = ports_->Command(dds::learner_command::kRestore, {}, &report, *it); !c.ok()) return c;
    if (!report.error().empty()) {
      spdlog::error("the learner cannot restore checkpoint {}: {}; trying the previous checkpoint", *it, report.error());
      continue;
    }
    if (report.counted_steps() != static_cast<uint64_t>(state.counts().counted_steps()))
      return Status::Internal("learner resumed at j = " + std::to_string(report.counted_steps()) + ", checkpoint " +
                              std::to_string(*it) + " is at " + std::to_string(state.counts().counted_steps()));
    if (Status r = ports_->RestoreFrom(&state); !r.ok()) return r.WithContext(path);
    const auto actor_size = static_cast<size_t>(nn::ParamCount(ports_->ActorShape()));
    if (Status r = erl_driver_ ? erl_driver_->RestoreFrom(state.erl_driver(), actor_size)
                               : lcerl_driver_->RestoreFrom(state.driver(), actor_size);
        !r.ok())
      return r.WithContext(path);
    link_->RestoreCounters({state.tasks_reissued(), state.workers_lost(), state.assignments_lost(),
                            state.tasks_timed_out(), state.results_refused()});
    // Requests are counted per process: the checkpoint's count is another process's.
    ports_->counts().set_checkpoint_requests_seen(role_.checkpoint_requests());
    checkpoint_sequence_ = *it;
    metrics_.Open(config_.output_dir(), config_.service().worker_lease_seconds(), state.counts().counted_steps());
    spdlog::info("resumed from checkpoint {}: j = {}, generation {}{}", *it, ports_->counted(), driver_->generation(),
                 lcerl_driver_ ? ", archive " + std::to_string(lcerl_driver_->archive().size()) : "");
    return Status::OK();
  }
  return Status::NotFound(dir + ": no checkpoint that both the coordinator and the learner can read");
}

}  // namespace lcerl::coordinator
