// The episode loop a rollout worker runs (fitness, elite episodes). It lives in common/episode because the learner
// runs the RL actor's own episodes with the same loop; these names keep the worker's spelling.
#pragma once

#include "common/episode/episode_runner.h"

namespace lcerl::rollout_worker {

using episode::ActionFn;
using episode::ActorPolicy;
using episode::EpisodeResult;
using episode::EvaluateFitness;
using episode::RunEpisode;
using episode::StepFn;
using episode::StepRecord;

}  // namespace lcerl::rollout_worker
