#include "learner/cemrl_gradient.h"

namespace lcerl::learner {

CemRlGradientStats CemRlGradient(Td3& td3, const ReplayBuffer& replay, const CemRlGradientOptions& options, Rng& rng,
                                 std::vector<float>* actor) {
  CemRlGradientStats stats;
  for (int step = 0; step < options.critic_steps; ++step) {
    const double loss = td3.UpdateCritics(replay, actor->data());
    if (step == 0) stats.critic_loss_first = loss;
    stats.critic_loss_last = loss;
  }
  if (options.actor.steps > 0)
    stats.actor = SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, options.actor, rng, actor,
                            &td3.lanes());
  return stats;
}

}  // namespace lcerl::learner
