// LcerlDriver: Algorithm 1's control flow, written once. The loop (RL episode, late-start gate, generation), a
// generation's five steps in order (f_before, the new population, archive + clustering selection, the elites'
// episodes, the best archive actor) and the output choice (lines 37-38) live here; everything that touches an env,
// a network or the wire is a port (LcerlPorts). The reference runner implements the ports in process, the
// coordinator service over DDS; because both run this code, "lockstep == reference" reduces to "each port computes
// the same thing".
//
// The driver owns the run's EA state (generation counter, archive, best archive actor, last elites) and writes
// final_actor.pb, best_archive_actor.pb and output.json into out_dir when the run ends. A role checkpoints the
// driver's state with SaveTo and puts it back with RestoreFrom before Run. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/nn/mlp_shape.h"
#include "common/util/status.h"
#include "coordinator/archive.h"
#include "coordinator/late_start_gate.h"
#include "coordinator/lcerl_driver_state.pb.h"
#include "common/io/run_records.h"

namespace lcerl::coordinator {

// An actor the driver hands around: an archive entry, an elite, the RL actor (id -1).
struct DriverActor {
  int64_t id = -1;
  double fitness = 0;
  std::vector<float> params;
};

// A child of the new population. The driver fills id and op (even i proximal: "dopm" | "proximal"; odd i "sgd");
// the port fills the rest.
struct DriverChild {
  io::ChildRecord record;  // id, op; the port sets fitness and, for proximal children, mutated/winner/rounds
  std::vector<float> params;
};

// One elite episode as run (noise-free unless lcerl.elite_exploration_noise), stored and trained on.
struct EliteEpisode {
  double episode_return = 0;  // of the steps within the budget
  int64_t steps = 0;          // within the budget
  bool whole = true;          // the episode ended by itself (not cut by the budget)
};

struct StepCounts {
  int64_t counted_steps = 0;    // j
  int64_t total_env_steps = 0;  // every training env step, counted or not
};

struct PolicyReturn {
  double mean = 0, std = 0;
};

// What the output choice needs: the RL actor's parameters and the fresh final_eval_episodes-episode evaluations.
struct OutputMeasurement {
  std::vector<float> rl_params;
  PolicyReturn rl;
  PolicyReturn best_elite;  // only when a best elite was given
};

// What the run cost, for output.json.
struct RunTotals {
  double wall_seconds = 0;
  int64_t updates = 0;
  double update_seconds = 0;
};

// The roles' side of Algorithm 1. Every method may block; a non-OK Status ends the run with it (Cancelled: stopped
// with a checkpoint). Calls come in Algorithm 1's order (lcerl_driver_test.cc pins it down).
class LcerlPorts {
 public:
  virtual ~LcerlPorts() = default;

  // j and the total env steps as of now.
  virtual StepCounts Counts() const = 0;
  // The actors' network shape (valid once the first RL actor is known).
  virtual const nn::MlpShape& ActorShape() const = 0;
  // Whether training is over: j reached the budget (lockstep), or the learner said so (async).
  virtual bool TrainingDone() const = 0;

  // The top of the loop, between two RL episodes, where no episode is under way: checkpoints (the driver's state
  // from driver.SaveTo), stop requests, test hooks.
  virtual Status BetweenEpisodes(const class LcerlDriver& driver) = 0;
  // Algorithm 1 lines 4-9: one RL episode, stored and trained on, curve rows written as their steps are reached
  // (async: the learner's progress since the last call).
  virtual Status RlPhase() = 0;
  // Async only: the gate is shut, so wait for the learner's progress. Lockstep: nothing.
  virtual Status AwaitRlProgress() = 0;

  // The current RL actor (the generation's parent), id -1.
  virtual Status RlActor(DriverActor* actor) = 0;
  // Algorithm 1 line 18 for the parent: mean return of lcerl.fitness_episodes episodes from generation g's
  // fitness resets.
  virtual Status Fitness(uint64_t generation, const std::vector<float>& params, double* fitness) = 0;
  // Lines 11-18: every child of `children` (ids and ops set) made from parent and evaluated the same way.
  virtual Status MakeChildren(uint64_t generation, const std::vector<float>& parent, double f_before,
                              std::vector<DriverChild>* children) = 0;
  // Clustering's l states from D, without replacement, from stream ("cluster-states", g).
  virtual Status ClusterStates(uint64_t generation, std::vector<float>* states) = 0;
  // Lines 27-34: each elite's episode in E's order, stored and trained on, until the budget; *episodes gets one
  // entry per episode run.
  virtual Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites,
                           std::vector<EliteEpisode>* episodes) = 0;
  // After every generation: the curve's best archive actor (the archive's best, or the best of E without one).
  virtual void BestArchiveChanged(const DriverActor& best) = 0;
  // The generation's record, for generations.jsonl (and metrics); seconds is its wall time.
  virtual Status GenerationDone(const io::GenerationRecord& record, double seconds) = 0;

  // Training is over: the last curve row, files closed.
  virtual Status EndTraining() = 0;
  // The output choice's measurements; best_elite null when no generation ran.
  virtual Status MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) = 0;
  virtual RunTotals Totals() const = 0;
};

class LcerlDriver {
 public:
  // config must be validated and outlive the driver; ports too.
  LcerlDriver(const config::RunConfig& config, std::string out_dir, LcerlPorts* ports);

  // The loop until the budget, then the output (files in out_dir). Call once.
  Status Run();

  // The EA state, for a role's checkpoint, and back (actor_size: the network's parameter count). RestoreFrom
  // changes nothing unless CheckState passes: Corruption naming what does not fit (an actor's size, a fitness or
  // parameter that is not finite, more entries than the archive or the population holds, a negative generation).
  void SaveTo(LcerlDriverState* state) const;
  Status RestoreFrom(const LcerlDriverState& state, size_t actor_size);
  static Status CheckState(const LcerlDriverState& state, const config::LcerlConfig& lcerl, size_t actor_size);

  const LateStartGate& gate() const { return gate_; }
  int64_t generation() const { return generation_; }
  const Archive& archive() const { return *archive_; }
  const DriverActor& best_archive() const { return best_archive_; }  // id -1 before the first generation
  const std::vector<DriverActor>& last_elites() const { return last_elites_; }
  const io::OutputRecord& output() const { return output_; }  // after Run

 private:
  Status Generation();
  Status Finish();
  // Diverged (naming what, the generation and j) unless value is finite: a NaN fitness would break the archive's
  // order and the clustering selection.
  Status RequireFinite(double value, const std::string& what) const;
  // E's actors, from the population or the archive.
  std::vector<DriverActor> EliteActors(const std::vector<int64_t>& ids, const std::vector<DriverChild>& children) const;

  const config::RunConfig& config_;
  const config::LcerlConfig& lcerl_;
  std::string out_dir_;
  LcerlPorts* ports_;
  LateStartGate gate_;
  int64_t generation_ = 0;
  std::unique_ptr<Archive> archive_;
  DriverActor best_archive_;
  std::vector<DriverActor> last_elites_;
  io::OutputRecord output_;
};

}  // namespace lcerl::coordinator
