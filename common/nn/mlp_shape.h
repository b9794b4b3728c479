// MlpShape: what a multilayer perceptron is, apart from its parameters (MuJoCo's model/data split).
// sizes = {input, hidden..., output}; every hidden layer is Linear + ReLU; the output layer is Linear, optionally
// followed by max_action * tanh (the actor). A plain value: copy freely, share between threads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace lcerl::nn {

enum class OutputActivation { kLinear = 0, kTanhScaled = 1 };

// Far above any network this learner trains (the config allows 16,384 x 64), far below int64's end.
inline constexpr int kMaxMlpWidth = 1 << 20;
inline constexpr size_t kMaxMlpLayers = 1024;

struct MlpShape {
  std::vector<int> sizes;  // layer widths, input first; at least two entries
  OutputActivation output = OutputActivation::kLinear;
  float max_action = 1.0f;  // scale of the tanh output; unused for kLinear

  int num_layers() const { return static_cast<int>(sizes.size()) - 1; }
  int input_dim() const { return sizes.front(); }
  int output_dim() const { return sizes.back(); }
  int max_width() const;
  // InvalidArgument unless there are 1 to kMaxMlpLayers layers, every width is in [1, kMaxMlpWidth], and
  // max_action is positive and finite (tanh output). The limits keep ParamCount far inside int64 for any shape
  // that passes, whatever a file or a sample claims.
  Status Validate() const;
};

// The TD3 networks (sfujim/TD3): actor obs -> hidden -> act with max_action * tanh; critic (obs ++ act) -> hidden -> 1.
MlpShape ActorShape(int obs_dim, int act_dim, float max_action, const std::vector<int>& hidden);
MlpShape CriticShape(int obs_dim, int act_dim, const std::vector<int>& hidden);

}  // namespace lcerl::nn
