// Noise-free evaluation of a policy (learning-curve measurements). It lives in common/episode because workers run
// the same measurement (MEASURE tasks); these names keep the learner's spelling.
#pragma once

#include "common/episode/evaluation.h"

namespace lcerl::learner {

using episode::EvalResult;
using episode::EvaluatePolicy;
using episode::Policy;

}  // namespace lcerl::learner
