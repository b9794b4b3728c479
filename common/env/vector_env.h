// VectorEnv: a small fixed set of instances of one task, stepped in one call, for workers that run several
// episodes at once. Buffers are laid out row-major ([num_envs x obs_dim], [num_envs x action_dim]).
// No automatic reset: an instance that was never reset, or whose episode ended, stays put until Reset(i, ...)
// is called; Step() skips it.
// Step() does not allocate. Thread safety: as Env (one thread at a time per VectorEnv).
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "common/env/env.h"
#include "common/env/registry.h"
#include "common/util/status.h"

namespace lcerl::env {

class VectorEnv {
 public:
  static StatusOr<std::unique_ptr<VectorEnv>> Make(std::string_view task, int num_envs,
                                                   const TaskOptions& options = {});

  const TaskSpec& spec() const { return envs_[0]->spec(); }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  Env& env(int i) { return *envs_[i]; }

  // Resets instance i, writing its observation to obs + i * obs_dim.
  void Reset(int i, Rng& rng, double* obs);
  void Reset(int i, uint64_t seed, double* obs);
  // Steps every instance whose episode is still running (results[i] of a skipped one has done() true from its last
  // step). actions: [num_envs x action_dim]; obs: [num_envs x obs_dim]; results: [num_envs].
  void Step(const double* actions, double* obs, StepResult* results);
  // Whether instance i's episode has ended (and not been reset since).
  bool done(int i) const { return done_[i] != 0; }

 private:
  explicit VectorEnv(std::vector<std::unique_ptr<Env>> envs);
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<char> done_;
};

}  // namespace lcerl::env
