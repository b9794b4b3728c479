// Running one episode of an action source on an env: the loop behind fitness evaluations, elite episodes and the
// RL actor's own episodes. The env's double observations are handed out as float32 (the networks' type); actions
// are used as given. An optional per-step callback sees every transition (to store it, count it and train on it)
// and may end the episode early (the step budget). Shared by the learner (the RL actor's own episodes), the
// rollout workers (fitness, elite episodes) and the reference runner, so all run the same loop bit for bit.
// Thread safety: as the Env and callbacks passed in.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/env/env.h"
#include "common/nn/mlp.h"
#include "common/rng/rng.h"

namespace lcerl::episode {

// Writes spec().action_dim floats for one observation (spec().obs_dim floats).
using ActionFn = std::function<void(const float* obs, float* action)>;

struct StepRecord {
  const float* obs;
  const float* action;
  float reward;
  const float* next_obs;
  bool terminated;  // the task's own end (stored as terminal); a time-limit truncation is not
  bool truncated;
  double episode_return;  // the return so far, this step's reward included, summed in double as EpisodeResult's
};
// Called after every step; returning false ends the episode after this step.
using StepFn = std::function<bool(const StepRecord& step)>;

struct EpisodeResult {
  double episode_return = 0;
  int64_t steps = 0;
  bool terminated = false;
  bool truncated = false;
  bool stopped = false;  // ended by the callback
};

// Resets env from reset_rng (one draw sequence per episode), then steps until done or until on_step returns false.
EpisodeResult RunEpisode(env::Env& env, Rng& reset_rng, const ActionFn& act, const StepFn& on_step = nullptr);

// An actor network as an ActionFn: max_action * tanh output, optionally plus N(0, exploration_std^2) clipped to the
// bounds (Algorithm 1's RL episodes), noise-free when exploration_std == 0 (fitness and elite episodes).
// Holds its own single-row Mlp; params must outlive it and may change between calls. Not thread-safe.
class ActorPolicy {
 public:
  ActorPolicy(const nn::MlpShape& shape, const float* params, const env::TaskSpec& spec, double exploration_std = 0,
              Rng* noise_rng = nullptr);
  void operator()(const float* obs, float* action);
  void set_params(const float* params) { params_ = params; }

 private:
  nn::Mlp<float> mlp_;
  const float* params_;
  std::vector<double> low_, high_;
  double exploration_std_;
  Rng* noise_rng_;
};

// Mean return of `episodes` noise-free episodes of the actor, resets drawn in sequence from reset_rng; env_steps
// (if non-null) gets the steps taken added. The fitness of Algorithm 1 line 18 and of the DOPM candidates.
double EvaluateFitness(env::Env& env, const nn::MlpShape& shape, const float* params, Rng reset_rng, int episodes,
                       int64_t* env_steps);

}  // namespace lcerl::episode
