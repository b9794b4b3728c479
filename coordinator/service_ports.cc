#include "coordinator/service_ports.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "common/dds/actor_message.h"
#include "common/dds/vocabulary.h"
#include "common/io/run_records.h"
#include "common/nn/flat_params.h"
#include "common/rng/lcerl_streams.h"
#include "coordinator/run_metrics.h"

namespace lcerl::coordinator {

ServicePorts::ServicePorts(dds::RoleProcess& role, CoordinatorLink* link, ServiceMetrics* metrics,
                           std::function<Status()> between_episodes)
    : role_(role), config_(role.config()), lcerl_(config_.lcerl()), link_(link), metrics_(metrics),
      between_episodes_(std::move(between_episodes)), async_(config_.service().mode() == config::ASYNC),
      every_step_(config_.budget().counting() == config::EVERY_STEP), budget_(config_.budget().counted_steps()),
      out_dir_(config_.output_dir()), curve_(this) {}

Status ServicePorts::CreateRunFiles() {
  auto curve = io::RecordFile::Create(out_dir_ + "/curve.csv", io::CurveHeader());
  if (!curve.ok()) return curve.status();
  auto generations = io::RecordFile::Create(out_dir_ + "/generations.jsonl", "");
  if (!generations.ok()) return generations.status();
  curve_file_.emplace(std::move(*curve));
  generations_file_.emplace(std::move(*generations));
  return Status::OK();
}

void ServicePorts::StartAsync() {
  if (!async_ended_) run_async_command_ = SendCommand(dds::learner_command::kRunAsync, {});
}

Status ServicePorts::EndAsyncSegment(bool yield_asked) {
  msg::LearnerReport report;
  if (Status s = link_->TakeReport(run_async_command_, &report); !s.ok()) return s;
  run_async_command_ = 0;
  TakeProgress();  // progress written before the segment's report
  counts_.set_counted_steps(static_cast<int64_t>(report.counted_steps()));
  counts_.set_rl_actor_version(report.actor_version());
  AddRows(report);
  if (!report.error().empty()) return Status::Internal("the learner failed RUN_ASYNC: " + report.error());
  async_ended_ = counted() >= budget_;
  if (!async_ended_ && !yield_asked)
    return Status::Internal("the learner ended RUN_ASYNC at j = " + std::to_string(counted()) +
                            ", before the budget of " + std::to_string(budget_) + ", unasked");
  return curve_.Flush(false);
}

Status ServicePorts::AwaitElitesApplied() {
  // At the budget the learner applies no more: the rest are not counted, by either side. A RUN_ASYNC answered
  // (the budget, or the learner failed) ends the wait too: the caller takes it next and says why.
  return link_->Await(
      [&] {
        DrainProgress();
        return elite_ledger_.AllApplied() || progress_.counted_steps() >= static_cast<uint64_t>(budget_) ||
               link_->ReportArrived(run_async_command_);
      },
      "the learner's transitions of the elites sent (it applies them as they arrive)");
}

Status ServicePorts::SaveTo(CoordinatorState* state) {
  // Async: nothing may be in flight (AwaitElitesApplied, EndAsyncSegment): a resumed run would not wait for it.
  if (async_ && (run_async_command_ != 0 || (!elite_ledger_.AllApplied() && counted() < budget_)))
    return Status::Internal("async checkpoint with the learner still running or elites not yet applied");
  *state->mutable_counts() = counts_;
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
  return Status::OK();
}

Status ServicePorts::RestoreFrom(CoordinatorState* state) {
  shape_ = nn::MlpShape();
  // A checkpoint of the late-start phase has no shape yet: as in a fresh run, the first generation learns it from
  // the RL actor's weights, and nothing restored holds an actor.
  if (!state->actor_layer_sizes().empty()) {
    shape_.sizes.assign(state->actor_layer_sizes().begin(), state->actor_layer_sizes().end());
    shape_.output = nn::OutputActivation::kTanhScaled;
    shape_.max_action = state->actor_max_action();
    if (Status s = shape_.Validate(); !s.ok()) return Status::Corruption("actor shape: " + s.message());
  }
  if (Status s = curve_.Restore(state->curve(), static_cast<size_t>(nn::ParamCount(shape_))); !s.ok()) return s;
  // Rows and generations written after the checkpoint are written again by the resumed run.
  auto curve = io::RecordFile::Reopen(out_dir_ + "/curve.csv", state->curve_bytes());
  if (!curve.ok()) return curve.status();
  auto generations = io::RecordFile::Reopen(out_dir_ + "/generations.jsonl", state->generations_bytes());
  if (!generations.ok()) return generations.status();
  curve_file_.emplace(std::move(*curve));
  generations_file_.emplace(std::move(*generations));
  // The RESTORE command that asked the learner for its side of this checkpoint took the next command id already.
  const uint64_t next_command = counts_.next_command_id();
  counts_ = std::move(*state->mutable_counts());
  counts_.set_next_command_id(next_command);
  start_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(state->wall_seconds()));
  return Status::OK();
}

uint64_t ServicePorts::Submit(msg::Task task, const DriverActor& actor, std::string_view origin) {
  const uint64_t id = NewTaskId();
  task.run_id(role_.run_id());
  task.task_id(id);
  dds::WireActor wire{static_cast<uint64_t>(std::max<int64_t>(actor.id, 0)), 0, std::string(origin), -1, shape_,
                      actor.params};
  dds::SetTaskActor(wire, &task);
  link_->Submit(std::move(task));
  return id;
}

Status ServicePorts::WaitWhilePaused() {
  if (!role_.paused()) return Status::OK();
  spdlog::info("paused at j = {} (run control PAUSE); RESUME continues", counted());
  const Status s = link_->Await([&] { return !role_.paused(); });
  if (s.ok()) spdlog::info("resumed at j = {}", counted());
  return s;
}

Status ServicePorts::Command(std::string_view kind, const std::vector<uint64_t>& elites,
                                         msg::LearnerReport* report, uint64_t checkpoint_sequence,
                                         const std::vector<uint64_t>& fitness_steps) {
  if (Status s = WaitWhilePaused(); !s.ok()) return s;
  const uint64_t id = SendCommand(kind, elites, checkpoint_sequence, fitness_steps);
  if (Status s = link_->TakeReport(id, report); !s.ok()) return s;
  counts_.set_counted_steps(static_cast<int64_t>(report->counted_steps()));
  counts_.set_rl_actor_version(report->actor_version());
  // CHECKPOINT and RESTORE errors are their callers' to handle (a checkpoint not taken, an older one tried).
  const bool handled_by_caller = kind == dds::learner_command::kCheckpoint || kind == dds::learner_command::kRestore;
  if (!report->error().empty() && !handled_by_caller)
    return Status::Internal("the learner failed " + std::string(kind) + ": " + report->error());
  return Status::OK();
}

uint64_t ServicePorts::SendCommand(std::string_view kind, const std::vector<uint64_t>& elites,
                                               uint64_t checkpoint_sequence,
                                               const std::vector<uint64_t>& fitness_steps) {
  msg::LearnerCommand c;
  c.run_id(role_.run_id());
  const uint64_t id = NewCommandId();
  c.command_id(id);
  c.kind(std::string(kind));
  c.generation(static_cast<uint32_t>(driver_->generation()));
  c.elite_task_ids(elites);
  c.checkpoint_sequence(checkpoint_sequence);
  c.fitness_steps(fitness_steps);
  link_->Send(c);
  return id;
}

void ServicePorts::SendStateRequest(uint64_t id, std::string_view source, int count, uint64_t index,
                                                std::string_view stream) {
  msg::StateSampleRequest q;
  q.run_id(role_.run_id());
  q.request_id(id);
  q.source(std::string(source));
  q.count(static_cast<uint32_t>(count));
  q.seed(index);
  q.without_replacement(true);
  q.stream(std::string(stream));
  // States are asked for once the actors' shape is known (the first RL actor arrived); before it, width 0 is
  // not checked.
  link_->Send(q, shape_.sizes.empty() ? 0u : static_cast<uint32_t>(shape_.input_dim()));
}

void ServicePorts::AddRows(const msg::LearnerReport& report) {
  for (size_t i = 0; i < report.eval_steps().size(); ++i) {
    const auto steps = static_cast<int64_t>(report.eval_steps()[i]);
    // The total at the measurement: EVERY_STEP's j then (past the label when fitness steps passed it).
    const int64_t total = every_step_ ? static_cast<int64_t>(report.eval_counted_steps()[i])
                                      : steps + counts_.fitness_steps();
    curve_.Add(steps, total, {report.eval_return_mean()[i], report.eval_return_std()[i]});
  }
}

uint64_t ServicePorts::SubmitMeasure(const DriverActor& actor) {
  msg::Task t;
  t.kind(std::string(dds::task_kind::kMeasure));
  t.seed(config_.seed() + static_cast<uint64_t>(config_.eval().seed_offset()));
  t.episodes(static_cast<uint32_t>(config_.eval().episodes()));
  return Submit(t, actor, dds::origin::kDopm);
}

Status ServicePorts::TakeMeasure(uint64_t task, PolicyReturn* result) {
  msg::TaskResult r;
  if (Status s = link_->TakeResult(task, &r); !s.ok()) return s;
  *result = {r.fitness(), r.return_std()};
  return Status::OK();
}

Status ServicePorts::WriteRow(io::CurveRow row) {
  row.wall_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  metrics_->Curve(row);
  return curve_file_->Append(io::CurveLine(row));
}

Status ServicePorts::RlActor(uint64_t version, DriverActor* actor) {
  if (Status s = link_->Await(
          [&] {
            const std::optional<uint64_t> latest = link_->LatestWeightsVersion();
            return latest && *latest >= version;
          },
          "version " + std::to_string(version) + " of the RL actor on lcerl/weights");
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

Status ServicePorts::LearnActorShape() {
  if (!shape_.sizes.empty()) return Status::OK();
  DriverActor current;
  return RlActor(counts_.rl_actor_version(), &current);
}

bool ServicePorts::TrainingDone() const {
  return async_ ? async_ended_ || link_->ReportArrived(run_async_command_) : counted() >= budget_;
}

Status ServicePorts::BetweenEpisodes(const Driver&) { return between_episodes_(); }

Status ServicePorts::RlPhase() {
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

Status ServicePorts::AwaitRlProgress() {
  if (!async_) return Status::OK();
  phase_ = counted() < config_.td3().start_steps() ? "warmup" : "rl-only";
  return link_->Await([&] {
    DrainProgress();
    return progress_news_ || link_->ReportArrived(run_async_command_);
  });
}

void ServicePorts::DrainProgress() {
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

void ServicePorts::TakeProgress() {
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

msg::Task ServicePorts::FitnessTask(uint64_t generation) const {
  msg::Task t;
  t.kind(std::string(dds::task_kind::kEvaluate));
  t.generation(static_cast<uint32_t>(generation));
  t.episodes(static_cast<uint32_t>(lcerl_.fitness_episodes()));
  return t;
}

Status ServicePorts::RlActor(DriverActor* actor) {
  phase_ = "evolution";
  return RlActor(counts_.rl_actor_version(), actor);  // async: the latest published
}

Status ServicePorts::Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) {
  msg::TaskResult r;
  const uint64_t task = Submit(FitnessTask(generation), DriverActor{-1, 0, params}, dds::origin::kRl);
  if (Status s = link_->TakeResult(task, &r); !s.ok()) return s;
  *fitness = r.fitness();
  AddFitnessSteps(r.env_steps());
  return CountFitnessSteps(r.fitness_call_steps());
}

Status ServicePorts::CountFitnessSteps(const std::vector<uint64_t>& steps_per_evaluation) {
  if (!every_step_ || steps_per_evaluation.empty()) return Status::OK();
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kFitnessSteps, {}, &report, 0, steps_per_evaluation); !s.ok())
    return s;
  AddRows(report);
  return curve_.Flush(false);
}

// Even i proximal (states from P), odd i SGD (made by the learner). Requests go out at once; each child's task
// goes to a worker as soon as its input is in.
Status ServicePorts::MakeChildren(uint64_t g, const std::vector<float>& parent_params, double f_before,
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
  if (Status s = link_->Await(submit_arrived, "the learner's states and SGD children of generation " + std::to_string(g));
      !s.ok())
    return s;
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

Status ServicePorts::ClusterStates(uint64_t g, std::vector<float>* states) {
  if (Status s = WaitWhilePaused(); !s.ok()) return s;
  const uint64_t id = NewRequestId();
  SendStateRequest(id, dds::state_source::kReplay, lcerl_.cluster_states(), g, streams::kClusterStates);
  msg::StateSampleReply reply;
  if (Status s = link_->Await([&] { return link_->TakeStateReply(id, &reply); },
                              "the learner's reply to state request " + std::to_string(id));
      !s.ok())
    return s;
  *states = std::move(reply.states());
  return Status::OK();
}

// The elites' episodes on workers; the learner applies their transitions in E's order.
Status ServicePorts::RunElites(uint64_t g, const std::vector<DriverActor>& elites,
                               const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes) {
  if (!async_) return LockstepElites(g, elites, streams, episodes);
  // Async, the bounded lag: this generation's elites wait until the learner applied the previous generation's
  // (or reached the budget); meanwhile it trains on those, and this generation's children ran on the workers.
  if (Status s = AwaitElitesApplied(); !s.ok()) return s;
  std::vector<uint64_t> elite_tasks;
  for (size_t e = 0; e < elites.size(); ++e) {
    elite_tasks.push_back(SubmitElite(g, elites[e], streams[e]));
    elite_ledger_.Submitted(elite_tasks.back());
  }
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

uint64_t ServicePorts::SubmitElite(uint64_t g, const DriverActor& elite, uint64_t stream) {
  msg::Task t;
  t.kind(std::string(dds::task_kind::kElite));
  t.generation(static_cast<uint32_t>(g));
  t.seed(stream);
  t.episodes(1);
  return Submit(t, elite, dds::origin::kDopm);
}

Status ServicePorts::GenerationDone(const io::GenerationRecord& record, double seconds) {
  metrics_->Generation(record, seconds);
  if (Status s = generations_file_->Append(io::GenerationJson(record)); !s.ok()) return s;
  double best = -std::numeric_limits<double>::infinity();
  for (const io::ChildRecord& child : record.children) best = std::max(best, child.fitness);
  spdlog::info("generation {} done: j = {}, {} children, best fitness {:.1f}", record.generation, counted(),
               record.children.size(), best);
  return curve_.Flush(false);
}

Status ServicePorts::LockstepElites(uint64_t g, const std::vector<DriverActor>& elites,
                                    const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes) {
  // Two windows out at most: within the learner's inbox (service.elite_window <= config::kLearnerEliteInbox / 2).
  const size_t n = elites.size(), window_size = static_cast<size_t>(config_.service().elite_window());
  std::vector<uint64_t> tasks;
  auto submit_window = [&] {
    for (size_t end = std::min(n, tasks.size() + window_size); tasks.size() < end;)
      tasks.push_back(SubmitElite(g, elites[tasks.size()], streams[tasks.size()]));
  };
  submit_window();
  submit_window();
  for (size_t from = 0; from < tasks.size(); from += window_size) {
    const std::vector<uint64_t> window(tasks.begin() + static_cast<std::ptrdiff_t>(from),
                                       tasks.begin() + static_cast<std::ptrdiff_t>(std::min(tasks.size(), from + window_size)));
    if (Status s = LockstepWindow(window, episodes); !s.ok()) return s;
    if (counted() < budget_) submit_window();
  }
  return Status::OK();
}

// Lockstep step 5: the learner applies the elites' transitions in E's order (ELITES); the budget cut is replayed
// on the elites' per-step returns, and the learner's counts are checked against it.
Status ServicePorts::LockstepWindow(const std::vector<uint64_t>& elite_tasks, std::vector<EliteEpisode>* episodes) {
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

Status ServicePorts::EndTraining() {
  if (async_ && !async_ended_)
    if (Status s = EndAsyncSegment(/*yield_asked=*/false); !s.ok()) return s;
  phase_ = "final-eval";
  msg::LearnerReport report;
  if (Status s = Command(dds::learner_command::kFinish, {}, &report); !s.ok()) return s;
  final_report_ = report;
  AddRows(report);
  if (Status s = curve_.Flush(true); !s.ok()) return s;
  if (Status s = curve_file_->Close(); !s.ok()) return s;
  return generations_file_->Close();
}

Status ServicePorts::MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) {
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

RunTotals ServicePorts::Totals() const {
  return {std::chrono::duration<double>(Clock::now() - start_).count(),
          static_cast<int64_t>(final_report_.updates()), final_report_.update_seconds()};
}

}  // namespace lcerl::coordinator
