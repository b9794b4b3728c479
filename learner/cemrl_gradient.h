// CEM-RL's gradient step for one individual (Pourchot & Sigaud 2019, as their es_grad.py does it; docs/baselines.md
// "CEM-RL"): the shared critics first take critic_steps updates with the individual as the target policy
// (Td3::UpdateCritics), then the individual takes actor.steps steps of -mean Q1(s, pi(s)) against the critic as it
// now is, with a fresh Adam (SgdMutate: their new optimiser per individual). In a generation their code does this
// for the first half of the population, critic_steps = (the last generation's steps) / (that half's size) and
// actor.steps = the last generation's steps. Draws the actor's batches from rng only; the critics' batches and
// smoothing noise are the learner's own streams (Td3). Not thread-safe: it drives td3.
#pragma once

#include <vector>

#include "common/rng/rng.h"
#include "learner/replay_buffer.h"
#include "learner/sgd_mutation.h"
#include "learner/td3.h"

namespace lcerl::learner {

struct CemRlGradientOptions {
  int critic_steps = 0;
  SgdMutationOptions actor;  // steps, batch, lr of the individual's own Adam
};

struct CemRlGradientStats {
  double critic_loss_first = 0, critic_loss_last = 0;  // the sum over critics, before the first and last step
  SgdMutationStats actor;
};

// *actor (ParamCount(td3.actor_shape()) values) is trained in place; replay must be non-empty.
CemRlGradientStats CemRlGradient(Td3& td3, const ReplayBuffer& replay, const CemRlGradientOptions& options, Rng& rng,
                                 std::vector<float>* actor);

}  // namespace lcerl::learner
