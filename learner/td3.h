// Td3: the TD3 learner (Fujimoto et al. 2018, as sfujim/TD3) and, as a configuration of the same code, the TD3
// paper's "OurDDPG" (one critic, no target smoothing, no policy delay). Owns actor, critics, their targets and
// Adam states, all as flat parameter vectors (common/nn/flat_params.h).
// One Update(): sample a batch; y = r + gamma (1 - terminated) min_k Q'_k(s', clip(pi'(s') + clip(noise)));
// Adam step on each critic's MSE; every policy_delay-th update an Adam step on -mean Q1(s, pi(s)) and Polyak
// updates of all targets. With threads == 2 the work runs in fixed two-way splits (twin critics as two tasks,
// batch halves elsewhere) on a persistent second thread; the split never depends on the thread count, so the same
// seed gives bit-identical parameters with 1 and 2 threads. No allocation per update.
// Not thread-safe: one thread drives a Td3.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/rng/rng.h"
#include "common/util/status.h"
#include "learner/replay_buffer.h"
#include "learner/trained_critic.h"
#include "learner/two_lane_executor.h"

namespace lcerl::learner {

class Td3State;  // learner/learner_state.proto

struct Td3Options {
  int obs_dim = 0;
  int act_dim = 0;
  float max_action = 1.0f;           // symmetric action bound; actor output is max_action * tanh
  std::vector<int> hidden = {256, 256};
  int num_critics = 2;               // 2: TD3's clipped double Q; 1: DDPG
  float policy_noise = 0.2f;         // target smoothing std, times max_action; 0 disables smoothing
  float noise_clip = 0.5f;           // times max_action
  int policy_delay = 2;              // actor and target updates every policy_delay-th update
  float gamma = 0.99f;
  float tau = 0.005f;
  int batch_size = 256;
  double actor_lr = 3e-4;
  double critic_lr = 3e-4;
  int threads = 1;                   // 1 or 2
  uint64_t seed = 0;                 // run seed: init, batch sampling and smoothing noise streams derive from it

  // TD3 defaults (spec) and OurDDPG (same networks and optimiser, one critic, no smoothing, no delay).
  static Td3Options Td3(int obs_dim, int act_dim, float max_action, uint64_t seed);
  static Td3Options Ddpg(int obs_dim, int act_dim, float max_action, uint64_t seed);
};

struct Td3UpdateStats {
  double critic_loss = 0;  // sum over critics of the MSE, before the step
  double actor_loss = 0;   // -mean Q1(s, pi(s)) before the step; 0 when the actor was not updated
  bool actor_updated = false;
};

class Td3 {
 public:
  explicit Td3(const Td3Options& options);

  // One update on a batch of options.batch_size transitions sampled from buffer (size() > 0).
  Td3UpdateStats Update(const ReplayBuffer& buffer);

  // CEM-RL's critic update (their es_grad.py, CriticTD3.update): Update()'s critic half with target_policy (a
  // flat actor of actor_shape(), e.g. an individual of the population) in the place of the target actor, then
  // the Polyak update of the critics' targets; the actor, its target and its Adam are left alone. Draws from the
  // same batch and smoothing streams as Update(), and counts as an update. Returns the critic loss before the
  // step (the sum over critics). No allocation.
  double UpdateCritics(const ReplayBuffer& buffer, const float* target_policy);

  // Noise-free action of the online actor for one observation (obs_dim -> act_dim floats).
  void Act(const float* obs, float* action);

  // The TD3 targets y for a given batch (rows <= batch_size; next_obs rows x obs_dim; standard_normals rows x
  // act_dim, used only with smoothing), from the current target networks. Update() computes the same internally.
  void ComputeTargets(const float* next_obs, const float* reward, const float* terminated,
                      const float* standard_normals, int rows, float* y);

  const Td3Options& options() const { return options_; }
  const nn::MlpShape& actor_shape() const { return actor_shape_; }
  const nn::MlpShape& critic_shape() const { return critic_shape_; }
  int64_t updates() const { return updates_; }
  // The update's two lanes, for other batch work of the learner between updates (SGD children).
  TwoLaneExecutor& lanes() { return executor_; }

  // Checkpoints: every parameter, target, Adam moment, stream and count that Update() and Act() read. RestoreFrom
  // takes a state saved by a Td3 of the same options; InvalidArgument naming what does not fit otherwise.
  void SaveTo(Td3State* state) const;
  Status RestoreFrom(const Td3State& state);

  // Flat parameter vectors (flat_params.h layout). Writing through the mutable views is allowed between updates
  // (e.g. adopting a mutated actor); it does not reset Adam.
  const std::vector<float>& actor() const { return actor_; }
  std::vector<float>& mutable_actor() { return actor_; }
  const std::vector<float>& actor_target() const { return actor_target_; }
  const std::vector<float>& critic(int k) const { return critics_[k].params; }
  const std::vector<float>& critic_target(int k) const { return critics_[k].target; }

 private:
  // Per-lane workspaces for the batch-half phases.
  struct Lane {
    std::unique_ptr<nn::Mlp<float>> actor_mlp, critic_mlp;
    std::vector<float> actor_grad, d_q, d_action;
    double actor_loss = 0;
  };

  void SampleBatch(const ReplayBuffer& buffer);
  // Phase A on rows of target_input_, the next actions from target_policy (Update: the target actor).
  void TargetsForRows(int lane, int first_row, int rows, const float* target_policy);
  // Phases A and B on the sampled batch: the targets, next actions from target_policy, then each critic's step.
  void CriticSteps(const float* target_policy);
  void CriticStep(int k);                                  // phase B
  void ActorHalf(int lane);                                // phase C
  void ApplyActorAndTargets(int lane);                     // phase D

  Td3Options options_;
  nn::MlpShape actor_shape_, critic_shape_;
  int input_stride_;  // obs_dim + act_dim: one critic input row
  std::vector<float> actor_, actor_target_;
  std::unique_ptr<nn::Adam> actor_adam_;
  std::vector<TrainedCritic> critics_;
  Lane lanes_[2];
  std::unique_ptr<nn::Mlp<float>> act_mlp_;  // single-sample inference
  // Batch storage, sampled straight into the networks' input layout.
  std::vector<float> batch_input_;   // B x (obs ++ act): critic training input, then [s, pi(s)] for the actor
  std::vector<float> target_input_;  // B x (obs ++ act): [s', smoothed pi'(s')]
  std::vector<float> reward_, terminated_, normals_, q_target_[2], y_;
  Rng sample_rng_;
  Rng noise_rng_[2];  // target smoothing noise, one stream per lane (rows of that lane)
  TwoLaneExecutor executor_;
  int64_t updates_ = 0;
};

}  // namespace lcerl::learner
