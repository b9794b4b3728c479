// TrainedCritic: one critic of an off-policy learner (TD3's twins, DDPG's one, SAC's twins): its parameters, its
// Polyak target, its Adam state and the workspaces of its training step, which TD3 (td3.h) and SAC (sac.h) take
// alike: an Adam step on the MSE against the targets y (td3_losses.h, CriticLossGrad). Not thread-safe; the
// learners step each critic on its own lane.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/rng/rng.h"
#include "common/util/status.h"

namespace lcerl::learner {

class CriticState;  // learner/learner_state.proto

struct TrainedCritic {
  std::vector<float> params, target, grad;
  std::unique_ptr<nn::Adam> adam;
  std::unique_ptr<nn::Mlp<float>> mlp;  // the training forward/backward of this critic (its own lane)
  std::vector<float> d_q;
  double loss = 0;  // the MSE before the latest step

  // PyTorch's initialisation from init (continuing whatever the caller drew from it before); target = params;
  // workspaces for batches of `batch` rows.
  void Init(const nn::MlpShape& shape, int batch, double lr, Rng& init);
  // One Adam step on the MSE against y over `batch` rows of inputs (row r at inputs + r * stride).
  void Step(const float* inputs, int stride, const float* y, int batch);
  // Checkpoints; RestoreFrom names the critic (`name`) in what it refuses (network_state.h).
  void SaveTo(CriticState* out) const;
  Status RestoreFrom(const CriticState& in, const std::string& name);
};

}  // namespace lcerl::learner
