#include "common/env/vector_env.h"

namespace lcerl::env {

VectorEnv::VectorEnv(std::vector<std::unique_ptr<Env>> envs) : envs_(std::move(envs)), done_(envs_.size(), 1) {}

StatusOr<std::unique_ptr<VectorEnv>> VectorEnv::Make(std::string_view task, int num_envs, const TaskOptions& options) {
  if (num_envs <= 0) return Status::InvalidArgument("num_envs must be positive");
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < num_envs; ++i) {
    StatusOr<std::unique_ptr<Env>> env = MakeEnv(task, options);
    if (!env.ok()) return env.status();
    envs.push_back(std::move(*env));
  }
  return std::unique_ptr<VectorEnv>(new VectorEnv(std::move(envs)));
}

void VectorEnv::Reset(int i, Rng& rng, double* obs) {
  envs_[i]->Reset(rng, obs + static_cast<size_t>(i) * spec().obs_dim);
  done_[i] = 0;
}

void VectorEnv::Reset(int i, uint64_t seed, double* obs) {
  envs_[i]->Reset(seed, obs + static_cast<size_t>(i) * spec().obs_dim);
  done_[i] = 0;
}

void VectorEnv::Step(const double* actions, double* obs, StepResult* results) {
  const size_t obs_dim = spec().obs_dim, act_dim = spec().action_dim;
  for (size_t i = 0; i < envs_.size(); ++i) {
    if (done_[i]) continue;
    results[i] = envs_[i]->Step(actions + i * act_dim, obs + i * obs_dim);
    done_[i] = results[i].done() ? 1 : 0;
  }
}

}  // namespace lcerl::env
