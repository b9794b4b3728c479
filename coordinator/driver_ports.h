// The ports of a driver: what a population-based algorithm's control flow (LcerlDriver for LCERL, ErlDriver for ERL
// and PDERL) asks of the roles. Everything that touches an env, a network or the wire is a port; the reference
// runner implements them in process, the coordinator service over DDS. Because every driver runs over the same
// ports, "lockstep == reference" reduces to "each port computes the same thing" for every algorithm.
// Plain data at the boundary; the ports are not thread-safe (a driver calls them from one thread).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/io/run_records.h"
#include "common/nn/mlp_shape.h"
#include "common/util/status.h"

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

// A driver, as the role that runs it sees it: Run it once; meanwhile the ports may read its progress (progress
// lines, checkpoints); after, its output.
class Driver {
 public:
  virtual ~Driver() = default;
  // Generations until the budget, then the output (the files of run_output.h). Call once.
  virtual Status Run() = 0;
  virtual const io::OutputRecord& output() const = 0;  // after Run
  virtual int64_t generation() const = 0;
  // The curve's second actor (LCERL: the archive's best; ERL: the population's champion); id -1 before the first
  // generation.
  virtual const DriverActor& best_archive() const = 0;
};

// The roles' side of a driver. Every method may block; a non-OK Status ends the run with it (Cancelled: stopped
// with a checkpoint). LcerlDriver calls them in Algorithm 1's order (lcerl_driver_test.cc pins it down), ErlDriver
// in ERL's (erl_driver_test.cc), CemRlDriver in CEM-RL's (cemrl_driver_test.cc); MakeChildren and ClusterStates
// are LCERL's only, AwaitRlProgress async LCERL's, the last three CEM-RL's (ports that do not run CEM-RL keep
// their defaults, which fail the run naming the port).
class DriverPorts {
 public:
  virtual ~DriverPorts() = default;

  // j and the total env steps as of now.
  virtual StepCounts Counts() const = 0;
  // The actors' network shape (valid once the first RL actor is known).
  virtual const nn::MlpShape& ActorShape() const = 0;
  // Whether training is over: j reached the budget (lockstep), or the learner said so (async).
  virtual bool TrainingDone() const = 0;

  // The top of the loop, between two RL episodes, where no episode is under way: checkpoints (the driver's state
  // from driver.SaveTo), stop requests, test hooks.
  virtual Status BetweenEpisodes(const Driver& driver) = 0;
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
  // entry per episode run. streams[e]: the index of episode e's reset and noise streams ("elite-reset",
  // "elite-noise"; LCERL: streams::EliteTask(g, N, e)). An actor may appear more than once (ERL's episodes per
  // actor).
  virtual Status RunElites(uint64_t generation, const std::vector<DriverActor>& elites,
                           const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes) = 0;
  // After every generation: the curve's best archive actor (the archive's best, or the best of E without one).
  virtual void BestArchiveChanged(const DriverActor& best) = 0;
  // The generation's record, for generations.jsonl (and metrics); seconds is its wall time.
  virtual Status GenerationDone(const io::GenerationRecord& record, double seconds) = 0;

  // CEM-RL's evaluations: RunElites's episodes, stored and counted but not trained on (its gradient steps are
  // TrainActors').
  virtual Status RunStoredEpisodes(uint64_t generation, const std::vector<DriverActor>& actors,
                                   const std::vector<uint64_t>& streams, std::vector<EliteEpisode>* episodes);
  // CEM-RL's gradient steps (learner/cemrl_gradient.h), actor by actor in order: the shared critics' critic_steps
  // updates with the actor as the target policy, then actor_steps of its own steps (batches from the stream
  // ("cemrl-actor", streams[i])); each actor's params replaced by the trained ones.
  virtual Status TrainActors(uint64_t generation, int critic_steps, int actor_steps,
                             const std::vector<uint64_t>& streams, std::vector<DriverActor>* actors);
  // CEM-RL: these parameters (the distribution's mean) become the RL actor, the curve's first actor and the
  // output's candidate; no optimiser state changes.
  virtual Status SetRlActor(const std::vector<float>& params);

  // Training is over: the last curve row, files closed.
  virtual Status EndTraining() = 0;
  // The output choice's measurements; best_elite null when no generation ran.
  virtual Status MeasureOutput(const DriverActor* best_elite, OutputMeasurement* out) = 0;
  virtual RunTotals Totals() const = 0;
};

}  // namespace lcerl::coordinator
