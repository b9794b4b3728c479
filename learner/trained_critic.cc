#include "learner/trained_critic.h"

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "learner/learner_state.pb.h"
#include "learner/network_state.h"
#include "learner/td3_losses.h"

namespace lcerl::learner {

void TrainedCritic::Init(const nn::MlpShape& shape, int batch, double lr, Rng& init) {
  params.resize(nn::ParamCount(shape));
  nn::InitPyTorchDefault(shape, init, params.data());
  target = params;
  grad.resize(params.size());
  adam = std::make_unique<nn::Adam>(params.size(), nn::AdamOptions{.lr = lr});
  mlp = std::make_unique<nn::Mlp<float>>(shape, batch);
  d_q.resize(batch);
}

void TrainedCritic::Step(const float* inputs, int stride, const float* y, int batch) {
  loss = CriticLossGrad(*mlp, params.data(), inputs, stride, y, batch, batch, grad.data(), d_q.data());
  adam->Step(params.data(), grad.data());
}

void TrainedCritic::SaveTo(CriticState* out) const {
  out->mutable_params()->Assign(params.begin(), params.end());
  out->mutable_target()->Assign(target.begin(), target.end());
  SaveAdam(*adam, out->mutable_adam());
}

Status TrainedCritic::RestoreFrom(const CriticState& in, const std::string& name) {
  if (Status s = RestoreParams(in.params(), name, &params); !s.ok()) return s;
  if (Status s = RestoreParams(in.target(), name + " target", &target); !s.ok()) return s;
  return RestoreAdam(in.adam(), name + " Adam", adam.get());
}

}  // namespace lcerl::learner
