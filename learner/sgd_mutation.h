// SGD mutation, the odd children of Algorithm 1 (line 16). The paper leaves it undefined; spec [R]: a fresh Adam
// (lr sgd_lr), `steps` steps, each on `batch` states drawn from D with replacement, minimising -mean Q1(s, pi_i(s))
// against the current critic, which stays frozen (no critic, target or Adam-state update). The loss is TD3's own
// actor loss (td3_losses.h), so the child moves as the RL actor's next updates would. Draws only from the caller's
// Rng. Thread-safe for distinct children (the critic and D are only read).
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"
#include "learner/replay_buffer.h"
#include "learner/two_lane_executor.h"

namespace lcerl::learner {

struct SgdMutationOptions {
  int steps = 100;
  int batch = 256;
  double lr = 3e-4;
};

struct SgdMutationStats {
  double loss_first = 0;  // -mean Q1 on the first batch, before the first step
  double loss_last = 0;   // -mean Q1 on the last batch, before the last step
};

// Mutates *actor (ParamCount(actor_shape) values) in place. critic: Q1's parameters (critic_shape: obs ++ act -> 1).
// D must be non-empty. Each step's batch is split into two fixed halves (the TD3 update's split) whose gradients
// Adam sums; lanes runs them in parallel (e.g. the learner's Td3::lanes()), null runs both here: the same bits.
SgdMutationStats SgdMutate(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                           const std::vector<float>& critic, const ReplayBuffer& replay,
                           const SgdMutationOptions& options, Rng& rng, std::vector<float>* actor,
                           TwoLaneExecutor* lanes = nullptr);

// The states SgdMutate(replay, rng) would draw, all at once: options.steps batches of options.batch rows
// (steps x batch x obs_dim, row-major), for a mutation that runs later on another thread while D changes.
std::vector<float> SampleSgdStates(const ReplayBuffer& replay, const SgdMutationOptions& options, Rng& rng);

// SgdMutate on states drawn beforehand by SampleSgdStates: the same child, bit for bit.
SgdMutationStats SgdMutateOnStates(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                                   const std::vector<float>& critic, const std::vector<float>& states,
                                   const SgdMutationOptions& options, std::vector<float>* actor,
                                   TwoLaneExecutor* lanes = nullptr);

// mean Q1(s, pi(s)) over states (rows x obs_dim, row-major): the quantity SGD mutation raises.
double MeanQ1(const nn::MlpShape& actor_shape, const std::vector<float>& actor, const nn::MlpShape& critic_shape,
              const std::vector<float>& critic, const std::vector<float>& states);

}  // namespace lcerl::learner
