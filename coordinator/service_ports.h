// ServicePorts: a driver's ports (driver_ports.h: LCERL's Algorithm 1, ERL's loop) over the coordinator's DDS link
// (coordinator_link.h), that is, what each step of the loop means in the distributed service (docs/service.md).
//   Lockstep: a LearnerCommand per RL episode (the learner runs it and answers with its j and measurements);
//   f_before and every child's fitness are tasks on workers, proximal children with states sampled by the learner
//   and SGD children made by it; ELITE tasks whose transitions the learner applies in E's order, every count
//   checked against the learner's (exactly once, the budget cut replayed).
//   Async: the learner runs RL episodes on its own (RUN_ASYNC); its progress reports give j and the curve; a
//   generation's elites wait only until the previous generation's were applied (EliteLedger).
// Curve rows (curve_rows.h) come from the learner's measurements plus MEASURE tasks for the best archive actor;
// rows go to curve.csv, generations to generations.jsonl. Owns the run's counts (ServiceCounts: j, fitness steps,
// ids, checkpoint schedule, elite transitions) as a checkpoint stores them; the service (coordinator_service.h)
// decides when to checkpoint, through the between-episodes hook.
// Thread safety: one thread, the coordinator's run.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/config.h"
#include "common/dds/role_process.h"
#include "common/io/record_file.h"
#include "coordinator/coordinator_link.h"
#include "coordinator/coordinator_state.pb.h"
#include "coordinator/curve_rows.h"
#include "coordinator/elite_ledger.h"
#include "coordinator/lcerl_driver.h"
#include "coordinator/step_accounting.h"

namespace lcerl::coordinator {

class ServiceMetrics;

class ServicePorts : public DriverPorts, public CurveRows::Ports {
 public:
  // between_episodes runs at the top of every loop iteration (checkpoints, a test's kill hook).
  ServicePorts(dds::RoleProcess& role, CoordinatorLink* link, ServiceMetrics* metrics,
               std::function<Status()> between_episodes);
  // The driver these ports serve (for the generation number in commands and logs); set before it runs.
  void set_driver(const Driver* driver) { driver_ = driver; }
  // The actors' shape from the learner's current RL actor, unless known already (a driver that makes actors
  // before it asks for the RL actor, as ERL's initial population, calls this first).
  Status LearnActorShape();

  // curve.csv (with its header) and generations.jsonl, new in output_dir.
  Status CreateRunFiles();
  // The clock of wall_seconds starts (after the peers were found).
  void Start() { start_ = Clock::now(); }
  // Async: RUN_ASYNC, after which the learner trains until the budget on its own (nothing once it got there).
  void StartAsync();
  // Async checkpoints: AwaitElitesApplied() waits until the learner applied every elite sent (or reached the
  // budget, or answered RUN_ASYNC); once a command is sent, the learner yields RUN_ASYNC to it at the end of its
  // RL episode, and EndAsyncSegment(true) takes RUN_ASYNC's answer (j, the rows, the progress before it).
  // StartAsync() then goes on. An answer below the budget when no command was sent is an error (Internal).
  Status AwaitElitesApplied();
  Status EndAsyncSegment(bool yield_asked);

  // A learner command and its answer (which sets j and the RL actor's version); waits while paused.
  Status Command(std::string_view kind, const std::vector<uint64_t>& elites, msg::LearnerReport* report,
                 uint64_t checkpoint_sequence = 0, const std::vector<uint64_t>& fitness_steps = {});

  // Checkpoints. FlushCurve() completes every pending row (no task in flight afterwards); SaveTo() writes the
  // ports' part of CoordinatorState (counts, curve rows, actor shape, wall time, the files made durable and their
  // lengths); RestoreFrom() takes it back and reopens the files cut to those lengths, keeping the next command id
  // (the RESTORE command took it).
  Status FlushCurve() { return curve_.Flush(true); }
  Status SaveTo(CoordinatorState* state);
  Status RestoreFrom(CoordinatorState* state);

  ServiceCounts& counts() { return counts_; }
  int64_t counted() const { return counts_.counted_steps(); }
  std::string_view phase() const { return phase_; }
  void set_phase(std::string phase) { phase_ = std::move(phase); }
  double last_rl_return() const { return curve_.last_rl_return(); }
  const msg::LearnerReport& final_report() const { return final_report_; }  // the learner's FINISH answer

  // DriverPorts
  StepCounts Counts() const override { return {counted(), TotalEnvSteps()}; }
  const nn::MlpShape& ActorShape() const override { return shape_; }
  bool TrainingDone() const override;
  Status BetweenEpisodes(const Driver& driver) override;
  Status RlPhase() override;
  Status AwaitRlProgress() override;
  Status RlActor(DriverActor* actor) override;
  Status Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) override;
  Status MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                      std::vector<DriverChild>* children) override;
  Status ClusterStates(uint64_t generation, std::vector<float>* states) override;
  Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites, const std::vector<uint64_t>& streams,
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
  using Clock = std::chrono::steady_clock;

  uint64_t SendCommand(std::string_view kind, const std::vector<uint64_t>& elites, uint64_t checkpoint_sequence = 0,
                       const std::vector<uint64_t>& fitness_steps = {});
  // Asks the learner for `count` states drawn without replacement from source (PERSONAL or REPLAY) with the
  // stream (name, index); the reply comes under request id.
  void SendStateRequest(uint64_t id, std::string_view source, int count, uint64_t index, std::string_view stream);
  // Elites in lockstep: windows of service.elite_window tasks go to the workers, at most two windows ahead of the
  // learner (whose inbox holds a bounded number of unapplied tasks); the learner applies each window's transitions
  // in E's order (LockstepWindow: the budget cut checked), and no window goes out once the budget is reached.
  Status LockstepElites(uint64_t generation, const std::vector<DriverActor>& elites,
                        const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes);
  Status LockstepWindow(const std::vector<uint64_t>& elite_tasks, std::vector<EliteEpisode>* episodes);
  uint64_t SubmitElite(uint64_t generation, const DriverActor& elite, uint64_t stream);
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
  // Run control PAUSE: no new work goes out (learner commands, state and SGD requests, task dispatch) until
  // RESUME; work already out finishes. Called before each of them; returns at once when not paused.
  Status WaitWhilePaused();
  // Every training env step: EVERY_STEP counts them all in j; PAPER_LITERAL leaves the fitness steps out of it.
  int64_t TotalEnvSteps() const {
    return coordinator::TotalEnvSteps(config_.budget().counting(), counted(), counts_.fitness_steps());
  }
  // EVERY_STEP: the learner advances j by each fitness evaluation's steps, in the reference runner's order, and
  // measures the curve at every multiple passed. PAPER_LITERAL: nothing.
  Status CountFitnessSteps(const std::vector<uint64_t>& steps_per_evaluation);
  void AddFitnessSteps(uint64_t steps) { counts_.set_fitness_steps(counts_.fitness_steps() + static_cast<int64_t>(steps)); }
  // The next task, state/SGD request and learner command ids (never 0).
  uint64_t NewTaskId() { const uint64_t id = counts_.next_task_id(); counts_.set_next_task_id(id + 1); return id; }
  uint64_t NewRequestId() { const uint64_t id = counts_.next_request_id(); counts_.set_next_request_id(id + 1); return id; }
  uint64_t NewCommandId() { const uint64_t id = counts_.next_command_id(); counts_.set_next_command_id(id + 1); return id; }

  dds::RoleProcess& role_;
  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  CoordinatorLink* const link_;
  ServiceMetrics* const metrics_;
  const std::function<Status()> between_episodes_;
  const Driver* driver_ = nullptr;
  const bool async_;
  const bool every_step_;  // budget.counting EVERY_STEP (lockstep only)
  const int64_t budget_;
  const std::string out_dir_;
  ServiceCounts counts_;  // j, steps, ids, checkpoint schedule, elite counts: as a checkpoint stores them
  nn::MlpShape shape_;
  CurveRows curve_;
  std::string phase_ = "idle";
  Clock::time_point start_ = Clock::now();
  std::optional<io::RecordFile> curve_file_, generations_file_;
  // Async mode: the RUN_ASYNC command running (0: none), answered when the learner reached the budget or yielded
  // to a checkpoint; whether an answer said the budget is reached.
  uint64_t run_async_command_ = 0;
  bool async_ended_ = false;
  msg::LearnerReport final_report_;
  // Async mode: the learner's progress not yet written (measurements, j); elite tasks submitted and not yet
  // applied by the learner (the lag bound: at most one generation's).
  msg::LearnerReport progress_;
  bool progress_news_ = false;
  EliteLedger elite_ledger_;
};

}  // namespace lcerl::coordinator
