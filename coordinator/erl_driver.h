// ErlDriver: ERL's loop (Khadka & Tumer 2018, as their public code runs it: docs/baselines.md "ERL") over the same
// ports as LCERL (driver_ports.h), so that it runs in the reference runner and in the service alike. One
// generation:
//   1. every individual's episodes_per_actor episodes, noise-free, stored, counted and trained on (RunElites, the
//      individuals in slot order, each one's episodes together); its fitness is their mean return;
//   2. the champion (the first highest fitness; the curve's second actor and, after the last generation, the
//      candidate output beside the RL actor) and the worst (the first lowest) are noted; a generation the budget
//      ends before its last episode is whole ends the run there, without a selection;
//   3. the new population: the SSNE epoch's plan (erl_epoch.h) applied with ERL's operators;
//   4. one RL episode (RlPhase: exploration noise, stored, counted, trained on step by step);
//   5. every sync_period generations the RL actor is copied into the worst individual's slot (with
//      sync_spares_champion, PDERL's guard, the next slot when that is where the champion's copy went).
// The population starts as population_size actors of PyTorch's default initialisation, individual i from stream
// ("erl-population", i). A run is a pure function of (config, options, what the ports return).
// Not thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"
#include "coordinator/driver_ports.h"
#include "coordinator/lcerl_driver_state.pb.h"
#include "coordinator/erl_epoch.h"
#include "coordinator/erl_operators.h"

namespace lcerl::coordinator {

struct ErlOptions {
  int population_size = 10;
  int episodes_per_actor = 1;      // their num_evals
  int sync_period = 10;            // generations; their omega
  bool sync_spares_champion = false;
  ErlEpochOptions epoch;
  ErlMutationOptions mutation;
};

// The options of a validated config's erl { ... } (lcerl_config.proto, ErlConfig).
ErlOptions ErlOptionsFromConfig(const config::ErlConfig& erl);

// InvalidArgument naming the field unless population_size >= 2, episodes_per_actor >= 1, sync_period >= 1 and the
// epoch's options pass CheckErlEpochOptions.
Status CheckErlOptions(const ErlOptions& options);

class ErlDriver : public Driver {
 public:
  // config (its seed, task name and budget) and ports must outlive the driver; options must pass CheckErlOptions.
  ErlDriver(const config::RunConfig& config, const ErlOptions& options, std::string out_dir, DriverPorts* ports);

  // Generations until the budget, then the output (files in out_dir, run_output.h). Call once.
  Status Run() override;

  int64_t generation() const override { return generation_; }
  const DriverActor& best_archive() const override { return champion_; }
  const std::vector<std::vector<float>>& population() const { return population_; }
  // How each slot's individual was made (records): "initial", "kept", "elite_copy", "crossover", "rl_sync", with
  // "+mutated" when mutated after.
  const std::vector<std::string>& origins() const { return origins_; }
  const io::OutputRecord& output() const override { return output_; }

  // The population's state between generations, for a role's checkpoint, and back (actor_size: the network's
  // parameter count). RestoreFrom changes nothing unless the state fits: Corruption naming what does not (a
  // population of another size, an actor of another size, a parameter that is not finite, a negative generation).
  void SaveTo(ErlDriverState* state) const;
  Status RestoreFrom(const ErlDriverState& state, size_t actor_size);
  // RestoreFrom's check alone, for a role that must know a checkpoint fits before it restores anything else.
  static Status CheckState(const ErlDriverState& state, const ErlOptions& options, size_t actor_size);

 private:
  Status Generation();
  Status RequireFinite(double value, const std::string& what) const;

  const config::RunConfig& config_;
  ErlOptions options_;
  std::string out_dir_;
  DriverPorts* ports_;
  int64_t generation_ = 0;
  std::vector<std::vector<float>> population_;
  std::vector<std::string> origins_;
  DriverActor champion_;  // of the last evaluated generation, as evaluated
  io::OutputRecord output_;
};

}  // namespace lcerl::coordinator
