// LcerlDriver: Algorithm 1's control flow, written once. The loop (RL episode, late-start gate, generation), a
// generation's five steps in order (f_before, the new population, archive + clustering selection, the elites'
// episodes, the best archive actor) and the output choice (lines 37-38) live here; everything that touches an env,
// a network or the wire is a port (driver_ports.h). The reference runner implements the ports in process, the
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
#include "coordinator/driver_ports.h"
#include "coordinator/late_start_gate.h"
#include "coordinator/lcerl_driver_state.pb.h"
#include "common/io/run_records.h"

namespace lcerl::coordinator {

class LcerlDriver : public Driver {
 public:
  // config must be validated and outlive the driver; ports too.
  LcerlDriver(const config::RunConfig& config, std::string out_dir, DriverPorts* ports);

  // The loop until the budget, then the output (files in out_dir). Call once.
  Status Run() override;

  // The EA state, for a role's checkpoint, and back (actor_size: the network's parameter count). RestoreFrom
  // changes nothing unless CheckState passes: Corruption naming what does not fit (an actor's size, a fitness or
  // parameter that is not finite, more entries than the archive or the population holds, a negative generation).
  void SaveTo(LcerlDriverState* state) const;
  Status RestoreFrom(const LcerlDriverState& state, size_t actor_size);
  static Status CheckState(const LcerlDriverState& state, const config::LcerlConfig& lcerl, size_t actor_size);

  const LateStartGate& gate() const { return gate_; }
  int64_t generation() const override { return generation_; }
  const Archive& archive() const { return *archive_; }
  const DriverActor& best_archive() const override { return best_archive_; }  // id -1 before the first generation
  const std::vector<DriverActor>& last_elites() const { return last_elites_; }
  const io::OutputRecord& output() const override { return output_; }  // after Run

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
  DriverPorts* ports_;
  LateStartGate gate_;
  int64_t generation_ = 0;
  std::unique_ptr<Archive> archive_;
  DriverActor best_archive_;
  std::vector<DriverActor> last_elites_;
  io::OutputRecord output_;
};

}  // namespace lcerl::coordinator
