#include "coordinator/coordinator_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>

#include "common/config/config.h"
#include "common/dds/actor_message.h"
#include "common/dds/vocabulary.h"
#include "common/io/checkpoint_file.h"
#include "common/io/record_file.h"
#include "common/io/run_records.h"
#include "common/nn/flat_params.h"
#include "common/rng/lcerl_streams.h"
#include "common/util/test_hooks.h"
#include "common/util/text.h"
#include "coordinator/archive.h"
#include "coordinator/coordinator_link.h"
#include "coordinator/coordinator_state.pb.h"
#include "coordinator/curve_rows.h"
#include "coordinator/elite_ledger.h"
#include "coordinator/lcerl_driver.h"
#include "coordinator/run_metrics.h"
#include "coordinator/service_report.h"

namespace lcerl::coordinator {
namespace {

using Clock = std::chrono::steady_clock;

TaskScheduler::Options SchedulerOptions(const config::ServiceConfig& service) {
  TaskScheduler::Options o;
  o.tasks_per_worker = service.tasks_per_worker();
  o.lease_seconds = service.worker_lease_seconds();
  return o;
}

}  // namespace

// Algorithm 1's ports (lcerl_driver.h) over DDS (coordinator_link.h): the learner trains, workers run episodes,
// this process decides and keeps the run's files and checkpoints.
class CoordinatorService::Impl : public LcerlPorts, public CurveRows::Ports {
 public:
  Impl(dds::RoleProcess& role, const CoordinatorOptions& options)
      : role_(role), options_(options), config_(role.config()), lcerl_(config_.lcerl()),
        driver_(config_, config_.output_dir(), this), curve_(this) {}
  Status Run();

  // LcerlPorts
  StepCounts Counts() const override { return {counted(), TotalEnvSteps()}; }
  const nn::MlpShape& ActorShape() const override { return shape_; }
  bool TrainingDone() const override;
  Status BetweenEpisodes(const LcerlDriver& driver) override;
  Status RlPhase() override;
  Status AwaitRlProgress() override;
  Status RlActor(DriverActor* actor) override;
  Status Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) override;
  Status MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                      std::vector<DriverChild>* children) override;
  Status ClusterStates(uint64_t generation, std::vector<float>* states) override;
  Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites,
                   std::vector<EliteEpisode>* episodes) override;
  void BestArchiveChanged(const DriverActor& best) override { curve_.BestArchiveChanged(best); }
  Status GenerationDone(const io::GenerationRecord& record, double seconds) override;
  Status EndTraining() override;
  Status MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) override;
  RunTotals Totals() const override;

  // CurveRows::Ports: the best archive actor measured by a MEASURE task; rows appended to curve.csv.
  uint64_t SubmitMeasure(const DriverActor& actor) override;
  bool MeasureDone(uint64_t task) override { return link_->ResultReady(task); }
  Status TakeMeasure(uint64_t task, PolicyReturn* result) override;
  Status WriteRow(io::CurveRow row) override;

 private:
  Status Setup();
  // Lockstep checkpoints: due at every checkpoint.interval_steps and on a CHECKPOINT request; Checkpoint() takes
  // one (a failed write is logged and the run goes on); Resume() finds the newest usable one and restores it.
  bool CheckpointDue() const;
  Status Checkpoint();
  Status Resume();
  Status SaveState(CoordinatorState* state);
  Status RestoreState(CoordinatorState state);
  std::string CheckpointDir() const { return out_dir_ + "/checkpoints"; }
  // A learner command and its answer (which sets j and the RL actor's version).
  Status Command(std::string_view kind, const std::vector<uint64_t>& elites, msg::LearnerReport* report,
                 uint64_t checkpoint_sequence = 0, const std::vector<uint64_t>& fitness_steps = {});
  uint64_t SendCommand(std::string_view kind, const std::vector<uint64_t>& elites, uint64_t checkpoint_sequence = 0,
                       const std::vector<uint64_t>& fitness_steps = {});
  // Asks the learner for `count` states drawn without replacement from source (PERSONAL or REPLAY) with the
  // stream (name, index); the reply comes under request id.
  void SendStateRequest(uint64_t id, std::string_view source, int count, uint64_t index, std::string_view stream);
  // Elites in lockstep: the learner applies their transitions in E's order; the budget cut checked.
  Status LockstepElites(const std::vector<uint64_t>& elite_tasks, std::vector<EliteEpisode>* episodes);
  // A fitness evaluation of generation g (f_before, SGD children).
  msg::Task FitnessTask(uint64_t generation) const;
  // Async: the learner's progress reports moved from the link into progress_ (the exactly-once ledger told of
  // each completed elite); TakeProgress() then writes their rows and checks the ledger.
  void DrainProgress();
  void TakeProgress();
  void AddRows(const msg::LearnerReport& report);  // the report's RL measurements, as curve rows
  // The RL actor of this version (async: of at least this version).
  Status RlActor(uint64_t version, DriverActor* actor);
  // A new task with this actor; its id.
  uint64_t Submit(msg::Task task, const DriverActor& actor, std::string_view origin);
  Status WriteServiceJson();
  // Run control PAUSE: no new work goes out (learner commands, state and SGD requests, task dispatch) until
  // RESUME; work already out finishes. Called before each of them; returns at once when not paused.
  Status WaitWhilePaused();
  void PublishStatus(bool now = false);  // at most once a second unless now
  int64_t counted() const { return counts_.counted_steps(); }
  // Every training env step: EVERY_STEP counts them all in j; PAPER_LITERAL leaves the fitness steps out of it.
  int64_t TotalEnvSteps() const { return every_step_ ? counted() : counted() + counts_.fitness_steps(); }
  // EVERY_STEP: the learner advances j by each fitness evaluation's steps, in the reference runner's order, and
  // measures the curve at every multiple passed. PAPER_LITERAL: nothing.
  Status CountFitnessSteps(const std::vector<uint64_t>& steps_per_evaluation);
  void AddFitnessSteps(uint64_t steps) { counts_.set_fitness_steps(counts_.fitness_steps() + static_cast<int64_t>(steps)); }
  // The next task, state/SGD request and learner command ids (never 0).
  uint64_t NewTaskId() { const uint64_t id = counts_.next_task_id(); counts_.set_next_task_id(id + 1); return id; }
  uint64_t NewRequestId() { const uint64_t id = counts_.next_request_id(); counts_.set_next_request_id(id + 1); return id; }
  uint64_t NewCommandId() { const uint64_t id = counts_.next_command_id(); counts_.set_next_command_id(id + 1); return id; }

  dds::RoleProcess& role_;
  const CoordinatorOptions options_;
  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  LcerlDriver driver_;  // Algorithm 1; calls back into this object's ports
  bool async_ = false;
  bool every_step_ = false;  // budget.counting EVERY_STEP (lockstep only)
  // Async mode: the RUN_ASYNC command, answered by the learner's final report when it reached the budget.
  uint64_t run_async_command_ = 0;
  std::string out_dir_;
  int64_t budget_ = 0;
  ServiceCounts counts_;  // j, steps, ids, checkpoint schedule, elite counts: as a checkpoint stores them
  uint64_t checkpoint_sequence_ = 0;
  // Test hook (LCERL_TEST_COORDINATOR_KILL_AT_STEP=j): SIGKILL itself before the first RL episode from j on.
  int64_t kill_at_step_ = -1;
  nn::MlpShape shape_;
  CurveRows curve_;
  std::string phase_ = "idle";
  Clock::time_point start_, last_status_;
  std::optional<io::RecordFile> curve_file_, generations_file_;
  msg::LearnerReport last_report_;  // the learner's FINISH report: its j, updates, duplicates dropped (service.json)
  // Async mode: the learner's progress not yet written (measurements, j); elite tasks submitted and not yet
  // applied by the learner (the lag bound: at most one generation's).
  msg::LearnerReport progress_;
  bool progress_news_ = false;
  EliteLedger elite_ledger_;
  ServiceMetrics metrics_;  // every role's metrics; declared before the link that feeds it, so it outlives it
  std::unique_ptr<CoordinatorLink> link_;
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
  out_dir_ = config_.output_dir();
  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) return Status::IOError(out_dir_ + ": cannot create directory: " + ec.message());
  metrics_.Open(out_dir_, config_.service().worker_lease_seconds());
  {
    std::ofstream text(out_dir_ + "/config.pbtxt", std::ios::trunc);
    text << config::EffectiveConfigText(config_);
    if (!text) return Status::IOError(out_dir_ + "/config.pbtxt: cannot write");
  }
  if (options_.resume) return Status::OK();  // Resume() reopens the files at the checkpoint's lengths
  auto curve = io::RecordFile::Create(out_dir_ + "/curve.csv", io::CurveHeader());
  if (!curve.ok()) return curve.status();
  auto generations = io::RecordFile::Create(out_dir_ + "/generations.jsonl", "");
  if (!generations.ok()) return generations.status();
  curve_file_.emplace(std::move(*curve));
  generations_file_.emplace(std::move(*generations));
  return Status::OK();
}

void CoordinatorService::Impl::PublishStatus(bool now) {
  const auto t = Clock::now();
  if (!now && t - last_status_ < std::chrono::seconds(1)) return;
  last_status_ = t;
  msg::CoordinatorStatus s;
  s.run_id(role_.run_id());
  s.process_id(role_.process_id());
  s.phase(role_.paused() ? "paused" : phase_);  // paused wherever the run is held
  s.counted_steps(static_cast<uint64_t>(counted()));
  s.total_env_steps(static_cast<uint64_t>(TotalEnvSteps()));
  s.budget_steps(static_cast<uint64_t>(budget_));
  s.generation(static_cast<uint32_t>(driver_.generation()));
  const Archive& archive = driver_.archive();
  s.archive_size(static_cast<uint32_t>(archive.size()));
  if (!archive.empty()) {
    double lo = archive.entries()[0].fitness, hi = lo, sum = 0;
    for (const ArchiveEntry& e : archive.entries()) lo = std::min(lo, e.fitness), hi = std::max(hi, e.fitness), sum += e.fitness;
    s.archive_min_fitness(lo);
    s.archive_max_fitness(hi);
    s.archive_mean_fitness(sum / archive.size());
    s.best_fitness(hi);
  }
  s.last_eval_return(curve_.last_rl_return());
  const int alive = link_->alive_workers();
  s.workers_alive(static_cast<uint32_t>(alive));
  metrics_.Workers(counted(), alive);
  link_->Publish(s);
}

uint64_t CoordinatorService::Impl::Submit(msg::Task task, const DriverActor& actor, std::string_view origin) {
  const uint64_t id = NewTaskId();
  task.run_id(role_.run_id());
  task.task_id(id);
  dds::WireActor wire{static_cast<uint64_t>(std::max<int64_t>(actor.id, 0)), 0, std::string(origin), -1, shape_,
                      actor.params};
  dds::SetTaskActor(wire, &task);
  link_->Submit(std::move(task));
  return id;
}

Status CoordinatorService::Impl::WaitWhilePaused() {
  if (!role_.paused()) return Status::OK();
  spdlog::info("paused at j = {} (run control PAUSE); RESUME continues", counted());
  const Status s = link_->Await([&] { return !role_.paused(); });
  if (s.ok()) spdlog::info("resumed at j = {}", counted());
  return s;
}

Status CoordinatorService::Impl::Command(std::string_view kind, const std::vector<uint64_t>& elites,
                                         msg::LearnerReport* report, uint64_t checkpoint_sequence,
                                         const std::vector<uint64_t>& fitness_steps) {
  if (Status s = WaitWhilePaused(); !s.ok()) return s;
  const uint64_t id = SendCommand(kind, elites, checkpoint_sequence, fitness_steps);
  if (Status s = link_->TakeReport(id, report); !s.ok()) return s;
  counts_.set_counted_steps(static_cast<int64_t>(report->counted_steps()));
  counts_.set_rl_actor_version(report->actor_version());
  return Status::OK();
}

uint64_t CoordinatorService::Impl::SendCommand(std::string_view kind, const std::vector<uint64_t>& elites,
                                               uint64_t checkpoint_sequence,
                                               const std::vector<uint64_t>& fitness_steps) {
  msg::LearnerCommand c;
  c.run_id(role_.run_id());
  const uint64_t id = NewCommandId();
  c.command_id(id);
  c.kind(std::string(kind));
  c.generation(static_cast<uint32_t>(driver_.generation()));
  c.elite_task_ids(elites);
  c.checkpoint_sequence(checkpoint_sequence);
  c.fitness_steps(fitness_steps);
  link_->Send(c);
  return id;
}

void CoordinatorService::Impl::SendStateRequest(uint64_t id, std::string_view source, int count, uint64_t index,
                                                std::string_view stream) {
  msg::StateSampleRequest q;
  q.run_id(role_.run_id());
  q.request_id(id);
  q.source(std::string(source));
  q.count(static_cast<uint32_t>(count));
  q.seed(index);
  q.without_replacement(true);
  q.stream(std::string(stream));
  link_->Send(q);
}

void CoordinatorService::Impl::AddRows(const msg::LearnerReport& report) {
  for (size_t i = 0; i < report.eval_steps().size(); ++i) {
    const auto steps = static_cast<int64_t>(report.eval_steps()[i]);
    // The total at the measurement: EVERY_STEP's j then (past the label when fitness steps passed it).
    const int64_t total = every_step_ ? static_cast<int64_t>(report.eval_counted_steps()[i])
                                      : steps + counts_.fitness_steps();
    curve_.Add(steps, total, {report.eval_return_mean()[i], report.eval_return_std()[i]});
  }
}

uint64_t CoordinatorService::Impl::SubmitMeasure(const DriverActor& actor) {
  msg::Task t;
  t.kind(std::string(dds::task_kind::kMeasure));
  t.seed(config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset()));
  t.episodes(static_cast<uint32_t>(config_.eval().episodes()));
  return Submit(t, actor, dds::origin::kDopm);
}

Status CoordinatorService::Impl::TakeMeasure(uint64_t task, PolicyReturn* result) {
  msg::TaskResult r;
  if (Status s = link_->TakeResult(task, &r); !s.ok()) return s;
  *result = {r.fitness(), r.return_std()};
  return Status::OK();
}

Status CoordinatorService::Impl::WriteRow(io::CurveRow row) {
  row.wall_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  metrics_.Curve(row);
  return curve_file_->Append(io::CurveLine(row));
}

Status CoordinatorService::Impl::RlActor(uint64_t version, DriverActor* actor) {
  if (Status s = link_->Await([&] {
        const std::optional<uint64_t> latest = link_->LatestWeightsVersion();
        return latest && *latest >= version;
      });
      !s.ok())
    return s;
  const msg::ActorWeights weights = *link_->LatestWeights();
  // Async: any version at least this one is the current parent.
  if (!async_ && weights.version() != version) return Status::Internal("missed RL actor version " + std::to_string(version));
  auto wire = dds::FromMessage(weights);
  if (!wire.ok()) return wire.status();
  shape_ = wire->shape;
  actor->id = -1;
  actor->params = std::move(wire->params);
  return Status::OK();
}

Status CoordinatorService::Impl::Run() {
  if (config_.algorithm() != config::LCERL) return Status::InvalidArgument("the service runs LCERL configs only");
  async_ = config_.service().mode() == config::ASYNC;
  every_step_ = config_.budget().counting() == config::EVERY_STEP;
  if (async_ && every_step_)
    return Status::InvalidArgument("budget.counting EVERY_STEP needs service.mode LOCKSTEP (async mode counts "
                                   "PAPER_LITERAL only)");
  budget_ = config_.budget().counted_steps();
  kill_at_step_ = TestHookStep("LCERL_TEST_COORDINATOR_KILL_AT_STEP");
  if (Status s = Setup(); !s.ok()) return s;
  spdlog::info("waiting for the learner and a worker");
  if (Status s = link_->Await([&] { return link_->PeersReady(); }); !s.ok()) return s;
  start_ = Clock::now();
  const int64_t interval = config_.checkpoint().interval_steps();
  counts_.set_next_checkpoint_step(interval > 0 ? interval : -1);
  if (options_.resume) {
    if (async_) return Status::InvalidArgument("--resume: checkpoints are taken in lockstep mode only");
    if (Status s = Resume(); !s.ok()) return s;
  } else if (async_ && interval > 0) {
    spdlog::info("async mode takes no checkpoints (checkpoint.interval_steps is for lockstep runs)");
  }
  spdlog::info("run {}: {} counted steps, EA from j = {} ({})", role_.run_id(), budget_,
               driver_.gate().late_start_step(), async_ ? "async" : "lockstep");
  // Async: the learner trains on whatever has arrived while generations run back to back once the gate is open;
  // it reports the budget reached in answer to RUN_ASYNC.
  if (async_) run_async_command_ = SendCommand(dds::learner_command::kRunAsync, {});
  if (Status s = driver_.Run(); !s.ok()) return s;

  if (Status s = WriteServiceJson(); !s.ok()) return s;
  phase_ = "done";
  PublishStatus(/*now=*/true);
  const io::OutputRecord& out = driver_.output();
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

bool CoordinatorService::Impl::TrainingDone() const {
  return async_ ? link_->ReportArrived(run_async_command_) : counted() >= budget_;
}

Status CoordinatorService::Impl::BetweenEpisodes(const LcerlDriver&) {
  if (async_) return Status::OK();
  if (CheckpointDue())
    if (Status s = Checkpoint(); !s.ok()) return s;
  if (kill_at_step_ >= 0 && counted() >= kill_at_step_) {
    spdlog::warn("test hook: killing this coordinator at j = {}", counted());
    std::raise(SIGKILL);
  }
  return Status::OK();
}

Status CoordinatorService::Impl::RlPhase() {
  if (async_) {
    TakeProgress();
    return curve_.Flush(false);
  }
  phase_ = counted() < config_.td3().start_steps() ? "warmup" : "rl-only";
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kRlEpisode, {}, &report); !s.ok()) return s;
  AddRows(report);
  return curve_.Flush(false);
}

Status CoordinatorService::Impl::AwaitRlProgress() {
  if (!async_) return Status::OK();
  phase_ = counted() < config_.td3().start_steps() ? "warmup" : "rl-only";
  return link_->Await([&] {
    DrainProgress();
    return progress_news_ || link_->ReportArrived(run_async_command_);
  });
}

void CoordinatorService::Impl::DrainProgress() {
  msg::LearnerReport p;
  if (!link_->TakeProgress(&p)) return;
  for (size_t i = 0; i < p.eval_steps().size(); ++i) {
    progress_.eval_steps().push_back(p.eval_steps()[i]);
    progress_.eval_return_mean().push_back(p.eval_return_mean()[i]);
    progress_.eval_return_std().push_back(p.eval_return_std()[i]);
    progress_.eval_counted_steps().push_back(p.eval_counted_steps()[i]);
  }
  for (size_t i = 0; i < p.completed_task_ids().size(); ++i)
    elite_ledger_.Applied(p.completed_task_ids()[i], static_cast<int64_t>(p.completed_task_steps()[i]));
  progress_.counted_steps(std::max(progress_.counted_steps(), p.counted_steps()));
  progress_news_ = true;
}

void CoordinatorService::Impl::TakeProgress() {
  DrainProgress();
  msg::LearnerReport p = std::move(progress_);
  progress_ = msg::LearnerReport();
  progress_.counted_steps(p.counted_steps());
  progress_news_ = false;
  int64_t expected = counts_.elite_transitions_expected(), applied = counts_.elite_transitions_applied();
  if (Status exact = elite_ledger_.Reconcile(&expected, &applied); !exact.ok()) link_->Fail(exact.message());
  counts_.set_elite_transitions_expected(expected);
  counts_.set_elite_transitions_applied(applied);
  counts_.set_counted_steps(std::max<int64_t>(counted(), static_cast<int64_t>(p.counted_steps())));
  AddRows(p);
}

msg::Task CoordinatorService::Impl::FitnessTask(uint64_t generation) const {
  msg::Task t;
  t.kind(std::string(dds::task_kind::kEvaluate));
  t.generation(static_cast<uint32_t>(generation));
  t.episodes(static_cast<uint32_t>(lcerl_.fitness_episodes()));
  return t;
}

Status CoordinatorService::Impl::RlActor(DriverActor* actor) {
  phase_ = "evolution";
  return RlActor(counts_.rl_actor_version(), actor);  // async: the latest published
}

Status CoordinatorService::Impl::Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) {
  msg::TaskResult r;
  const uint64_t task = Submit(FitnessTask(generation), DriverActor{-1, 0, params}, dds::origin::kRl);
  if (Status s = link_->TakeResult(task, &r); !s.ok()) return s;
  *fitness = r.fitness();
  AddFitnessSteps(r.env_steps());
  return CountFitnessSteps(r.fitness_call_steps());
}

Status CoordinatorService::Impl::CountFitnessSteps(const std::vector<uint64_t>& steps_per_evaluation) {
  if (!every_step_ || steps_per_evaluation.empty()) return Status::OK();
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kFitnessSteps, {}, &report, 0, steps_per_evaluation); !s.ok())
    return s;
  AddRows(report);
  return curve_.Flush(false);
}

// Even i proximal (states from P), odd i SGD (made by the learner). Requests go out at once; each child's task
// goes to a worker as soon as its input is in.
Status CoordinatorService::Impl::MakeChildren(uint64_t g, const std::vector<float>& parent_params, double f_before,
                                              std::vector<DriverChild>* population) {
  if (Status s = WaitWhilePaused(); !s.ok()) return s;
  std::vector<DriverChild>& children = *population;
  const size_t n = children.size();
  const DriverActor parent{-1, 0, parent_params};
  std::vector<uint64_t> request(n), task(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t child_id = static_cast<uint64_t>(children[i].record.id);
    request[i] = NewRequestId();
    if (children[i].record.op != "sgd") {
      SendStateRequest(request[i], dds::state_source::kPersonal, lcerl_.sensitivity_states(), child_id,
                       streams::kSensitivityStates);
    } else {
      msg::SgdChildRequest q;
      q.run_id(role_.run_id());
      q.request_id(request[i]);
      q.child_actor_id(child_id);
      q.seed(child_id);
      q.steps(static_cast<uint32_t>(lcerl_.sgd_steps()));
      link_->Send(q);
    }
  }
  // Each child's task goes out as its input arrives, in the children's order among those that arrived together.
  size_t submitted = 0;
  auto submit_arrived = [&] {
    for (size_t i = 0; i < n; ++i) {
      if (task[i] != 0) continue;
      msg::StateSampleReply reply;
      msg::ActorWeights child;
      if (children[i].record.op != "sgd" && link_->TakeStateReply(request[i], &reply)) {
        msg::Task t;
        t.kind(std::string(dds::task_kind::kMutate));
        t.generation(static_cast<uint32_t>(g));
        t.seed(static_cast<uint64_t>(children[i].record.id));
        t.episodes(static_cast<uint32_t>(lcerl_.fitness_episodes()));
        t.mutation(std::string(lcerl_.mutation() == config::DOPM ? dds::mutation::kDopm : dds::mutation::kProximal));
        t.sigma(lcerl_.mutation_sigma());
        t.f_before(f_before);
        t.state_count(reply.count());
        t.states(reply.states());
        task[i] = Submit(t, parent, dds::origin::kRl);
        ++submitted;
      } else if (children[i].record.op == "sgd" && link_->TakeSgdChild(request[i], &child)) {
        children[i].params = child.parameters();
        task[i] = Submit(FitnessTask(g), DriverActor{children[i].record.id, 0, children[i].params}, dds::origin::kSgd);
        ++submitted;
      }
    }
    return submitted == n;
  };
  if (Status s = link_->Await(submit_arrived); !s.ok()) return s;
  std::vector<uint64_t> evaluation_steps;  // every child's fitness evaluations, in the children's order
  for (size_t i = 0; i < n; ++i) {
    msg::TaskResult r;
    if (Status s = link_->TakeResult(task[i], &r); !s.ok()) return s;
    AddFitnessSteps(r.env_steps());
    evaluation_steps.insert(evaluation_steps.end(), r.fitness_call_steps().begin(), r.fitness_call_steps().end());
    io::ChildRecord& record = children[i].record;
    record.fitness = r.fitness();
    if (record.op != "sgd") {
      record.mutated = true;
      record.winner = r.mutation_winner();
      for (size_t k = 0; k < r.round_sigma().size(); ++k)
        record.rounds.push_back({r.round_sigma()[k], r.round_alpha()[k], r.round_f_plus()[k], r.round_f_minus()[k]});
      children[i].params = r.actor_parameters();
    }
  }
  return CountFitnessSteps(evaluation_steps);
}

Status CoordinatorService::Impl::ClusterStates(uint64_t g, std::vector<float>* states) {
  if (Status s = WaitWhilePaused(); !s.ok()) return s;
  const uint64_t id = NewRequestId();
  SendStateRequest(id, dds::state_source::kReplay, lcerl_.cluster_states(), g, streams::kClusterStates);
  msg::StateSampleReply reply;
  if (Status s = link_->Await([&] { return link_->TakeStateReply(id, &reply); }); !s.ok()) return s;
  *states = std::move(reply.states());
  return Status::OK();
}

// The elites' episodes on workers; the learner applies their transitions in E's order.
Status CoordinatorService::Impl::RunElites(uint64_t g, const std::vector<DriverActor>& elites,
                                           std::vector<EliteEpisode>* episodes) {
  const int n = lcerl_.population_size();
  if (async_) {
    // Bounded lag: this generation's elites wait until the learner applied the previous generation's (or
    // reached the budget); meanwhile it trains on those, and this generation's children ran on the workers.
    if (Status s = link_->Await([&] {
          DrainProgress();
          return elite_ledger_.AllApplied() || progress_.counted_steps() >= static_cast<uint64_t>(budget_);
        });
        !s.ok())
      return s;
  }
  std::vector<uint64_t> elite_tasks;
  for (size_t e = 0; e < elites.size(); ++e) {
    msg::Task t;
    t.kind(std::string(dds::task_kind::kElite));
    t.generation(static_cast<uint32_t>(g));
    t.seed(streams::EliteTask(g, n, static_cast<int>(e)));
    t.episodes(1);
    const uint64_t task_id = Submit(t, elites[e], dds::origin::kDopm);
    elite_tasks.push_back(task_id);
    if (async_) elite_ledger_.Submitted(task_id);
  }
  if (!async_) return LockstepElites(elite_tasks, episodes);
  // The learner takes the transitions as they come; the record keeps each elite's whole episode.
  for (uint64_t task_id : elite_tasks) {
    msg::TaskResult r;
    if (Status s = link_->TakeResult(task_id, &r); !s.ok()) return s;
    const int64_t steps = static_cast<int64_t>(r.step_returns().size());
    episodes->push_back({steps > 0 ? r.step_returns()[steps - 1] : 0.0, steps, /*whole=*/true});
    elite_ledger_.EpisodeRan(task_id, steps);
  }
  TakeProgress();
  return Status::OK();
}

Status CoordinatorService::Impl::GenerationDone(const io::GenerationRecord& record, double seconds) {
  metrics_.Generation(record, seconds);
  if (Status s = generations_file_->Append(io::GenerationJson(record)); !s.ok()) return s;
  spdlog::info("generation {} done: j = {}, f_before {:.1f}, archive {}", record.generation, counted(),
               record.f_before, driver_.archive().size());
  return curve_.Flush(false);
}

// Lockstep step 5: the learner applies the elites' transitions in E's order (ELITES); the budget cut is replayed
// on the elites' per-step returns, and the learner's counts are checked against it.
Status CoordinatorService::Impl::LockstepElites(const std::vector<uint64_t>& elite_tasks,
                                                std::vector<EliteEpisode>* episodes) {
  const int64_t counted_before_elites = counted();
  msg::TaskResult r;
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kElites, elite_tasks, &report); !s.ok()) return s;
  AddRows(report);
  int64_t j = counted_before_elites;
  for (size_t e = 0; e < elite_tasks.size(); ++e) {
    if (Status s = link_->TakeResult(elite_tasks[e], &r); !s.ok()) return s;
    if (j >= budget_) continue;  // the budget ended E before this elite (its result is dropped)
    const int64_t episode_steps = static_cast<int64_t>(r.step_returns().size());
    const int64_t steps = std::min<int64_t>(episode_steps, budget_ - j);
    episodes->push_back({steps > 0 ? r.step_returns()[steps - 1] : 0.0, steps, steps == episode_steps});
    j += steps;
    // Exactly once: the learner applied as many of this elite's transitions as its episode had within the
    // budget, whichever workers (one that died, the one that re-ran it) delivered them.
    const int64_t applied = e < report.elite_steps().size() ? static_cast<int64_t>(report.elite_steps()[e]) : 0;
    if (applied != steps)
      return Status::Internal("learner applied " + std::to_string(applied) + " transitions of elite task " +
                              std::to_string(elite_tasks[e]) + ", its episode has " + std::to_string(steps));
    counts_.set_elite_transitions_expected(counts_.elite_transitions_expected() + steps);
    counts_.set_elite_transitions_applied(counts_.elite_transitions_applied() + applied);
  }
  if (j != counted())
    return Status::Internal("learner counted " + std::to_string(counted()) + " after the elites, expected " +
                            std::to_string(j));
  return Status::OK();
}

Status CoordinatorService::Impl::EndTraining() {
  if (async_) {
    msg::LearnerReport report;
    if (Status s = link_->TakeReport(run_async_command_, &report); !s.ok()) return s;
    TakeProgress();  // progress written before the final report
    counts_.set_counted_steps(static_cast<int64_t>(report.counted_steps()));
    counts_.set_rl_actor_version(report.actor_version());
    AddRows(report);
    if (Status s = curve_.Flush(false); !s.ok()) return s;
  }
  phase_ = "final-eval";
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kFinish, {}, &report); !s.ok()) return s;
  last_report_ = report;
  AddRows(report);
  if (Status s = curve_.Flush(true); !s.ok()) return s;
  if (Status s = curve_file_->Close(); !s.ok()) return s;
  return generations_file_->Close();
}

Status CoordinatorService::Impl::MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) {
  DriverActor rl;
  if (Status s = RlActor(counts_.rl_actor_version(), &rl); !s.ok()) return s;
  msg::Task measure;
  measure.kind(std::string(dds::task_kind::kMeasure));
  measure.seed(config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset()));
  measure.episodes(static_cast<uint32_t>(lcerl_.final_eval_episodes()));
  const uint64_t rl_task = Submit(measure, rl, dds::origin::kRl);
  const uint64_t elite_task = best_elite ? Submit(measure, *best_elite, dds::origin::kDopm) : 0;
  msg::TaskResult rl_eval, elite_eval;
  if (Status s = link_->TakeResult(rl_task, &rl_eval); !s.ok()) return s;
  if (best_elite)
    if (Status s = link_->TakeResult(elite_task, &elite_eval); !s.ok()) return s;
  out->rl_params = std::move(rl.params);
  out->rl = {rl_eval.fitness(), rl_eval.return_std()};
  out->best_elite = {elite_eval.fitness(), elite_eval.return_std()};
  return Status::OK();
}

RunTotals CoordinatorService::Impl::Totals() const {
  return {std::chrono::duration<double>(Clock::now() - start_).count(),
          static_cast<int64_t>(last_report_.updates()), last_report_.update_seconds()};
}

Status CoordinatorService::Impl::WriteServiceJson() {
  ServiceReport r;
  const msg::LearnerReport& l = last_report_;
  r.mode = config::ServiceMode_Name(config_.service().mode());
  r.budget_steps = budget_;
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
  r.elite_transitions_expected = counts_.elite_transitions_expected();
  r.elite_transitions_applied = counts_.elite_transitions_applied();
  link_->FillDelivery(&r);
  return WriteTextFileAtomically(out_dir_ + "/service.json", ServiceReportJson(r));
}

bool CoordinatorService::Impl::CheckpointDue() const {
  const int64_t next = counts_.next_checkpoint_step();
  return (next > 0 && counted() >= next) || role_.checkpoint_requests() > counts_.checkpoint_requests_seen();
}

Status CoordinatorService::Impl::SaveState(CoordinatorState* state) {
  *state->mutable_counts() = counts_;
  driver_.SaveTo(state->mutable_driver());
  *state->mutable_curve() = curve_.state();
  for (int size : shape_.sizes) state->add_actor_layer_sizes(size);
  state->set_actor_max_action(shape_.max_action);
  state->set_wall_seconds(std::chrono::duration<double>(Clock::now() - start_).count());
  // On disk before the checkpoint that records their lengths.
  auto curve_bytes = curve_file_->Sync();
  if (!curve_bytes.ok()) return curve_bytes.status();
  auto generations_bytes = generations_file_->Sync();
  if (!generations_bytes.ok()) return generations_bytes.status();
  state->set_curve_bytes(*curve_bytes);
  state->set_generations_bytes(*generations_bytes);
  const TaskScheduler::Counters scheduling = link_->counters();
  state->set_tasks_reissued(scheduling.tasks_reissued);
  state->set_workers_lost(scheduling.workers_lost);
  state->set_assignments_lost(scheduling.assignments_lost);
  return Status::OK();
}

Status CoordinatorService::Impl::RestoreState(CoordinatorState state) {
  if (!state.has_counts() || !state.has_driver())
    return Status::Corruption("a checkpoint of an older lcerl (no service counts or Algorithm 1 state): start the "
                              "run afresh");
  shape_.sizes.assign(state.actor_layer_sizes().begin(), state.actor_layer_sizes().end());
  shape_.output = nn::OutputActivation::kTanhScaled;
  shape_.max_action = state.actor_max_action();
  if (Status s = shape_.Validate(); !s.ok()) return Status::Corruption("actor shape: " + s.message());
  const auto actor_size = static_cast<size_t>(nn::ParamCount(shape_));
  if (Status s = driver_.RestoreFrom(state.driver(), actor_size); !s.ok()) return s;
  if (Status s = curve_.Restore(state.curve(), actor_size); !s.ok()) return s;
  // Rows and generations written after the checkpoint are written again by the resumed run.
  auto curve = io::RecordFile::Reopen(out_dir_ + "/curve.csv", state.curve_bytes());
  if (!curve.ok()) return curve.status();
  auto generations = io::RecordFile::Reopen(out_dir_ + "/generations.jsonl", state.generations_bytes());
  if (!generations.ok()) return generations.status();
  curve_file_.emplace(std::move(*curve));
  generations_file_.emplace(std::move(*generations));
  // The RESTORE command that asked the learner for its side of this checkpoint took the next command id already.
  const uint64_t next_command = counts_.next_command_id();
  counts_ = std::move(*state.mutable_counts());
  counts_.set_next_command_id(next_command);
  start_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(state.wall_seconds()));
  link_->RestoreCounters({state.tasks_reissued(), state.workers_lost(), state.assignments_lost()});
  return Status::OK();
}

Status CoordinatorService::Impl::Checkpoint() {
  // Quiescent point: the rows still waiting for a best-archive measurement are completed first, so the
  // checkpoint holds no task in flight.
  if (Status s = curve_.Flush(true); !s.ok()) return s;
  counts_.set_checkpoint_requests_seen(role_.checkpoint_requests());
  const int64_t interval = config_.checkpoint().interval_steps();
  if (interval > 0) counts_.set_next_checkpoint_step((counted() / interval + 1) * interval);
  const uint64_t sequence = ++checkpoint_sequence_;
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kCheckpoint, {}, &report, sequence); !s.ok()) return s;
  if (!report.error().empty()) {
    spdlog::error("checkpoint {} not taken: the learner failed: {}", sequence, report.error());
    return Status::OK();
  }
  CoordinatorState state;
  io::CheckpointHeader header;
  header.set_role("coordinator");
  header.set_sequence(sequence);
  header.set_counted_steps(counted());
  header.set_config_text(config::DefiningConfigText(config_));
  const std::string dir = CheckpointDir(), path = io::CheckpointPath(dir, "coordinator", sequence);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  Status s = ec ? Status::IOError(dir + ": cannot create: " + ec.message()) : SaveState(&state);
  if (s.ok()) s = io::WriteCheckpointFile(path, header, state, {});
  if (!s.ok()) {
    spdlog::error("checkpoint {} not taken: {}", sequence, s.ToString());
    return Status::OK();
  }
  io::PruneCheckpoints(dir, "coordinator", 2);
  spdlog::info("checkpoint {} at j = {}, generation {}: {}", sequence, counted(), driver_.generation(), path);
  return Status::OK();
}

Status CoordinatorService::Impl::Resume() {
  const std::string dir = CheckpointDir();
  std::vector<uint64_t> sequences = io::ListCheckpoints(dir, "coordinator");
  if (sequences.empty()) return Status::NotFound(dir + ": no coordinator checkpoint to resume from");
  const std::string config_text = config::DefiningConfigText(config_);
  for (auto it = sequences.rbegin(); it != sequences.rend(); ++it) {
    const std::string path = io::CheckpointPath(dir, "coordinator", *it);
    CoordinatorState state;
    if (auto read = io::ReadCheckpointState(path, "coordinator", *it, config_text, &state,
                                              config::NormalizeDefiningConfigText); !read.ok()) {
      spdlog::error("{}; trying the previous checkpoint", read.status().ToString());
      continue;
    }
    if (!state.has_counts()) {
      spdlog::error("{}: a checkpoint of an older lcerl (no service counts); trying the previous checkpoint", path);
      continue;
    }
    counts_.set_next_command_id(state.counts().next_command_id());
    msg::LearnerReport report;
    if (Status c = Command(dds::learner_command::kRestore, {}, &report, *it); !c.ok()) return c;
    if (!report.error().empty()) {
      spdlog::error("the learner cannot restore checkpoint {}: {}; trying the previous checkpoint", *it, report.error());
      continue;
    }
    if (report.counted_steps() != static_cast<uint64_t>(state.counts().counted_steps()))
      return Status::Internal("learner resumed at j = " + std::to_string(report.counted_steps()) + ", checkpoint " +
                              std::to_string(*it) + " is at " + std::to_string(state.counts().counted_steps()));
    if (Status r = RestoreState(state); !r.ok()) return r.WithContext(path);
    checkpoint_sequence_ = *it;
    spdlog::info("resumed from checkpoint {}: j = {}, generation {}, archive {}", *it, counted(),
                 driver_.generation(), driver_.archive().size());
    return Status::OK();
  }
  return Status::NotFound(dir + ": no checkpoint that both the coordinator and the learner can read");
}

}  // namespace lcerl::coordinator
