// Sac: the soft actor-critic learner of Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and Applications"
// (arXiv:1812.05905; its Table 1's hyperparameters are the defaults): a squashed-Gaussian actor (sac_losses.h),
// twin critics with Polyak targets (no target actor), and the automatic temperature: alpha = exp(log_alpha), with
// log_alpha trained so that the policy's entropy stays near target_entropy (default -|A|).
// One Update(): sample a batch; a' ~ pi(s'); y = r + gamma (1 - terminated) (min_k Q'_k(s', a') - alpha log pi(a'|s'));
// an Adam step on each critic's MSE; an Adam step on the actor's mean (alpha log pi(a|s) - min_k Q_k(s, a)) with
// a ~ pi(s) reparameterised and the critics just stepped; an Adam step on log_alpha with that batch's log pi; the
// critics' targets follow (every update: the paper's target update interval 1). alpha in the targets and the
// actor loss is the one from before this update's temperature step (pranz24/pytorch-soft-actor-critic's order [C]).
// Runs on TD3's kernels and its fixed two-lane split (td3.h): the same seed gives bit-identical parameters with 1
// and 2 threads. No allocation per update.
// Not thread-safe: one thread drives a Sac.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/rng/rng.h"
#include "common/util/status.h"
#include "learner/replay_buffer.h"
#include "learner/sac_losses.h"
#include "learner/trained_critic.h"
#include "learner/two_lane_executor.h"

namespace lcerl::learner {

class SacState;  // learner/learner_state.proto

struct SacOptions {
  int obs_dim = 0;
  int act_dim = 0;
  float max_action = 1.0f;            // symmetric action bound: actions are max_action * tanh(u)
  std::vector<int> hidden = {256, 256};
  float gamma = 0.99f;
  float tau = 0.005f;
  int batch_size = 256;
  double actor_lr = 3e-4;
  double critic_lr = 3e-4;
  double alpha_lr = 3e-4;
  double initial_alpha = 1.0;         // [C] softlearning's 1.0: log_alpha starts at 0
  bool auto_alpha = true;             // false: alpha stays initial_alpha
  double target_entropy = std::numeric_limits<double>::quiet_NaN();  // NaN: -act_dim
  float log_std_min = -20.0f;
  float log_std_max = 2.0f;
  int threads = 1;                    // 1 or 2
  uint64_t seed = 0;                  // run seed: init, batch sampling and the policy's noise streams derive from it

  double TargetEntropy() const { return std::isnan(target_entropy) ? -static_cast<double>(act_dim) : target_entropy; }
};

struct SacUpdateStats {
  double critic_loss = 0;  // sum over both critics of the MSE, before the step
  double actor_loss = 0;   // mean (alpha log pi - min Q) before the step
  double alpha = 0;        // after this update's temperature step
  double entropy = 0;      // -mean log pi(a|s) of the actor's batch
};

class Sac {
 public:
  explicit Sac(const SacOptions& options);

  // One update on a batch of options.batch_size transitions sampled from buffer (size() > 0).
  SacUpdateStats Update(const ReplayBuffer& buffer);

  // The deterministic action max_action tanh(mean) for one observation (evaluation).
  void Act(const float* obs, float* action);
  // An action drawn from the policy for one observation with rng's standard normals (exploration).
  void SampleAction(const float* obs, Rng& rng, float* action);

  const SacOptions& options() const { return options_; }
  // The actor network: obs -> hidden -> [mean | log_std] (2 act_dim, linear output).
  const nn::MlpShape& actor_shape() const { return actor_shape_; }
  const nn::MlpShape& critic_shape() const { return critic_shape_; }
  int64_t updates() const { return updates_; }
  double alpha() const { return std::exp(log_alpha_); }
  TwoLaneExecutor& lanes() { return executor_; }

  // Checkpoints: every parameter, target, Adam moment, stream and count that Update() and the actions read.
  // RestoreFrom takes a state saved by a Sac of the same options; InvalidArgument or Corruption naming what does
  // not fit otherwise.
  void SaveTo(SacState* state) const;
  Status RestoreFrom(const SacState& state);

  // The deterministic policy as an actor file's network (common/nn/actor_file.h): obs -> hidden -> act with
  // max_action tanh, the mean half of the head (its rows of the last layer).
  void DeterministicActor(nn::MlpShape* shape, std::vector<float>* params) const;

  const std::vector<float>& actor() const { return actor_; }
  const std::vector<float>& critic(int k) const { return critics_[k].params; }
  const std::vector<float>& critic_target(int k) const { return critics_[k].target; }

 private:
  // Per-lane workspaces for the batch-half phases.
  struct Lane {
    std::unique_ptr<nn::Mlp<float>> actor_mlp, critic_mlp[2];
    std::vector<float> actor_grad, log_prob, d_q1, d_q2, d_action1, d_action2, d_head;
    double actor_loss = 0, log_prob_sum = 0;
  };

  void TargetsForRows(int lane, int first_row, int rows);  // phase A on rows of target_input_
  void CriticStep(int k);                                  // phase B
  void ActorHalf(int lane);                                // phase C
  void ApplyActorTemperatureAndTargets(int lane);          // phase D
  void DrawNormals(int lane, float* normals, int rows);

  SacOptions options_;
  SquashedGaussian policy_;
  nn::MlpShape actor_shape_, critic_shape_;
  int input_stride_;  // obs_dim + act_dim: one critic input row
  std::vector<float> actor_;
  std::unique_ptr<nn::Adam> actor_adam_;
  float log_alpha_ = 0;
  std::unique_ptr<nn::Adam> alpha_adam_;
  float alpha_grad_ = 0;
  TrainedCritic critics_[2];
  Lane lanes_[2];
  std::unique_ptr<nn::Mlp<float>> act_mlp_;  // single-sample inference
  std::vector<float> act_normals_, act_log_prob_;
  // Batch storage, sampled straight into the networks' input layout.
  std::vector<float> batch_input_;   // B x (obs ++ act): critic training input, then [s, a ~ pi(s)] for the actor
  std::vector<float> target_input_;  // B x (obs ++ act): [s', a' ~ pi(s')]
  std::vector<float> reward_, terminated_, next_normals_, actor_normals_, next_log_prob_, q_target_[2], y_;
  Rng sample_rng_;
  Rng noise_rng_[2];  // the policy's noise for the batch, one stream per lane (rows of that lane)
  TwoLaneExecutor executor_;
  int64_t updates_ = 0;
};

}  // namespace lcerl::learner
