// LearnerRun: the learner's side of one service run, without DDS: the RL trainer (rl_trainer.h: TD3, D, P), j,
// the learning curve's schedule, and what each coordinator command does to them (docs/service.md, "One
// generation"). The learner service (learner_service.h) receives commands, requests and elite transitions over
// DDS, calls these, and publishes what they produce.
//   RlEpisode      the RL actor's episode; lockstep: one update per stored step.
//   ApplyElites    the named ELITE tasks' transitions in E's order, transition k only once it is here (the
//                  source blocks), one update each, until each episode's end or the budget.
//   CountFitness   EVERY_STEP: j advanced by each fitness evaluation's steps in turn.
//   Finish         the curve's row at the budget, if it is not written yet.
//   RunAsync       async mode: RL episodes until the budget (or, at an episode's end, until the service asks it
//                  to yield to a command), updates at service.update_to_data_ratio, the service's work (arrived
//                  elites, requests, progress) between two steps.
// A curve measurement is taken at the exact step j reaches each multiple of eval.interval_steps (and the budget);
// its row goes into the report passed in (with a side thread: later, through TakeSideEvals()).
// Thread safety: one thread calls it. With a side thread (async, service.side_thread), SGD children and
// evaluations run there on copies; StopSideThread() runs what is queued and joins it.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "common/config/config.h"
#include "common/dds/actor_message.h"
#include "common/dds/message_types.h"
#include "common/env/env.h"
#include "common/io/checkpoint_file.h"
#include "common/util/status.h"
#include "learner/elite_inbox.h"
#include "learner/learner_state.pb.h"
#include "learner/rl_trainer.h"
#include "learner/side_thread.h"

namespace lcerl::learner {

class LearnerRun {
 public:
  struct Hooks {
    std::function<bool()> stopping;  // the process is asked to stop: long loops return
    std::function<void()> heartbeat;  // every 256 counted steps (the status sample)
  };
  // What ApplyElites' source says about transition k of a task: here (*step filled), the episode ended before
  // k, or the process is stopping.
  enum class Fetch { kStep, kEnded, kStopped };
  using EliteSource = std::function<Fetch(uint64_t task, int64_t k, EliteInbox::Step* step)>;

  // config validated, an LCERL service config. InvalidArgument for an unknown task or a bad
  // service.update_to_data_ratio; async + EVERY_STEP is refused.
  static StatusOr<std::unique_ptr<LearnerRun>> Create(const config::RunConfig& config, Hooks hooks);
  ~LearnerRun();

  // Pins the update thread (one lane; two lanes are pinned by Td3's executor) and, in async mode with
  // service.side_thread, starts the side thread on the CPUs the updates do not use (allowed_cpus: those this
  // process may use, read before the trainer pinned this thread).
  void PlaceThreads(const std::vector<int>& allowed_cpus);
  void StopSideThread();
  bool has_side_thread() const { return side_ != nullptr; }

  // Lockstep commands; measurements go into report. ApplyElites records each elite's applied steps in
  // report.elite_steps and returns false when stopped part-way (no answer is due then).
  void MaybeEvaluate(msg::LearnerReport* report);  // the rows due at the current j (before every command)
  void RlEpisode(msg::LearnerReport* report);
  bool ApplyElites(const std::vector<uint64_t>& tasks, const EliteSource& source, msg::LearnerReport* report);
  void CountFitness(const std::vector<uint64_t>& steps_per_evaluation, msg::LearnerReport* report);
  void Finish(msg::LearnerReport* report);

  // Async: RL episodes until the budget or stopping(); after each step between_steps(report) (the service's
  // arrived elites, requests, progress and pause), after each episode after_episode(report). Returns early, at
  // an episode's end, when yield() says so (a checkpoint is asked for); the side thread's work is then finished
  // and its rows are in report, so that nothing measured is only in flight.
  void RunAsync(msg::LearnerReport* report, const std::function<void(msg::LearnerReport*)>& between_steps,
                const std::function<void(msg::LearnerReport*)>& after_episode, const std::function<bool()>& yield);
  // Async: one arrived elite transition stored (its updates follow the ratio) and the rows it makes due.
  void ApplyArrived(const EliteInbox::Step& step, msg::LearnerReport* report);
  // Side-thread rows finished since the last call, into report.
  void TakeSideEvals(msg::LearnerReport* report);

  // Requests. The SGD child of D and critic 1 as they are now, handed to publish (on the side thread when there
  // is one, where publish then runs); the states drawn for a state-sample request.
  void MakeSgdChild(const msg::SgdChildRequest& request, std::function<void(dds::WireActor)> publish);
  std::vector<float> SampleStates(const msg::StateSampleRequest& request) const;

  // Checkpoints: the trainer, j and the curve's schedule, the actor versions' and update credit's part of the
  // learner's state (the service adds the rest).
  void SaveTo(LearnerServiceState* state, std::vector<io::CheckpointBlob>* blobs) const;
  Status RestoreFrom(const LearnerServiceState& state, const io::CheckpointContents& contents);
  // A learner that has not counted a step (RESTORE may only load into one).
  bool fresh() const { return counted_ == 0; }
  void Reset() { counted_ = 0; }  // after a failed RESTORE: fresh again

  // The RL actor's versions: NextVersion() makes the one to publish (after a restore, the restored one again).
  uint64_t NextVersion() { return published_version_ = next_version_++; }
  uint64_t published_version() const { return published_version_; }

  int64_t counted() const { return counted_; }
  int64_t budget() const { return budget_; }
  const env::TaskSpec& spec() const { return rl_env_->spec(); }
  RlTrainer& trainer() { return *trainer_; }
  const RlTrainer& trainer() const { return *trainer_; }
  const nn::MlpShape& actor_shape() const { return actor_shape_; }
  // Where the learner's time goes: since the warm-up's end (0 before); in learning-curve evaluations and SGD
  // children (with a side thread, only it adds to them).
  double update_phase_seconds() const;
  double eval_seconds() const { return eval_seconds_; }
  double sgd_seconds() const { return sgd_seconds_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct EvalRow {
    int64_t label;
    int64_t counted;  // j when measured
    double mean, std;
  };
  LearnerRun(const config::RunConfig& config, Hooks hooks) : config_(config), hooks_(std::move(hooks)) {}
  // One stored transition of the RL actor or an elite, then its update (lockstep: one; async: per
  // service.update_to_data_ratio); false once the budget is reached.
  bool OnStep(const float* obs, const float* action, float reward, const float* next_obs, bool terminated, bool rl);
  // The learning curve's point at j = label: the RL actor's evaluation, into report (or onto the side thread).
  void Measure(int64_t label, msg::LearnerReport* report);
  static void AddRow(const EvalRow& row, msg::LearnerReport* report);

  const config::RunConfig config_;  // a copy: the run may outlive the caller's
  const Hooks hooks_;
  int64_t budget_ = 0;
  bool async_ = false;
  double update_to_data_ = 1, update_credit_ = 0;
  // Test hook (LCERL_TEST_LEARNER_KILL_AT_STEP=j): SIGKILL itself when its j reaches this, a crash mid-run.
  int64_t kill_at_step_ = -1;
  std::unique_ptr<env::Env> rl_env_, eval_env_;
  std::unique_ptr<RlTrainer> trainer_;
  nn::MlpShape actor_shape_, critic_shape_;
  int64_t counted_ = 0, next_eval_ = 0, last_row_ = -1;
  uint64_t next_version_ = 0, published_version_ = 0;
  std::optional<Clock::time_point> first_update_;  // the warm-up's end
  double eval_seconds_ = 0, sgd_seconds_ = 0;
  std::mutex side_mu_;
  std::vector<EvalRow> side_evals_;  // under side_mu_: rows the side thread finished, not taken yet
  // Declared last so that it is destroyed (its queued jobs run) while everything its jobs use still exists.
  std::unique_ptr<SideThread> side_;
};

}  // namespace lcerl::learner
