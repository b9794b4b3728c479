// CemRlDriver: CEM-RL's loop (Pourchot & Sigaud 2019, as their es_grad.py runs it: docs/baselines.md "CEM-RL") over
// the same ports as LCERL and ERL (driver_ports.h). The distribution (SepCem, cem.h) starts at the learner's
// initial actor. One generation g:
//   1. population_size samples (SepCem::Ask, stream ("cemrl-ask", g));
//   2. once j > gradient_start_steps, the first trained_individuals of them take CEM-RL's gradient steps
//      (TrainActors): the critics' (last generation's steps) / trained_individuals updates, then the actor's (last
//      generation's steps) steps;
//   3. one noise-free episode of each sample (RunStoredEpisodes: stored and counted, not trained on); its return
//      is the sample's fitness. A generation the budget ends before its last episode is whole ends the run there,
//      without a Tell;
//   4. the champion (the first highest fitness: the curve's second actor and the output's candidate beside the
//      mean) is noted; SepCem::Tell with the samples as evaluated (trained ones included: their code is
//      Lamarckian);
//   5. the new mean becomes the RL actor (SetRlActor): their reported policy, the curve's first actor.
// A run is a pure function of (config, options, what the ports return). Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"
#include "coordinator/cem.h"
#include "coordinator/driver_ports.h"
#include "coordinator/lcerl_driver_state.pb.h"

namespace lcerl::coordinator {

struct CemRlOptions {
  CemOptions cem;
  int trained_individuals = 5;
  int64_t gradient_start_steps = 10000;
};

// The options of a validated config's cemrl { ... } (lcerl_config.proto, CemRlConfig).
CemRlOptions CemRlOptionsFromConfig(const config::CemRlConfig& cemrl);

// InvalidArgument naming the field unless the CEM's options pass CheckCemOptions and 0 <= trained_individuals <=
// population and gradient_start_steps >= 0.
Status CheckCemRlOptions(const CemRlOptions& options);

class CemRlDriver : public Driver {
 public:
  // config (its seed, task name and budget) and ports must outlive the driver; options must pass
  // CheckCemRlOptions.
  CemRlDriver(const config::RunConfig& config, const CemRlOptions& options, std::string out_dir, DriverPorts* ports);

  Status Run() override;
  int64_t generation() const override { return generation_; }
  const DriverActor& best_archive() const override { return champion_; }
  const io::OutputRecord& output() const override { return output_; }
  // The distribution (absent until Run has the initial actor, or a state was restored).
  const SepCem* cem() const { return cem_ ? &*cem_ : nullptr; }

  // The distribution and the last generation's, between generations, for a role's checkpoint, and back
  // (actor_size: the network's parameter count). RestoreFrom changes nothing unless CheckState passes: Corruption
  // naming what does not fit (a mean of another size, a value that is not finite, a variance that is not
  // positive, a negative generation or step count).
  void SaveTo(CemRlDriverState* state) const;
  Status RestoreFrom(const CemRlDriverState& state, size_t actor_size);
  static Status CheckState(const CemRlDriverState& state, size_t actor_size);

 private:
  Status Generation();

  const config::RunConfig& config_;
  CemRlOptions options_;
  std::string out_dir_;
  DriverPorts* ports_;
  int64_t generation_ = 0;
  std::optional<SepCem> cem_;
  int64_t last_generation_steps_ = 0;
  DriverActor champion_;  // of the last evaluated generation, as evaluated
  io::OutputRecord output_;
};

}  // namespace lcerl::coordinator
