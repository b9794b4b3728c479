// A rule-based dispatcher for MEMG-v0 that needs no learning, for scale (issue 8): the CHP follows the heat demand
// (never exporting), and at the day's peak price it covers the whole net electric demand; the thermal store takes
// the CHP's surplus heat and gives it back when the CHP falls short; the boiler covers the rest of the heat; the
// battery charges at full power at the day's cheapest price (and from surplus PV) and discharges at the peak.
// It reads the env's current hour and storage state (not the observation). Thread safety: as the env.
#pragma once

#include "common/env/memg/memg_env.h"
#include "common/env/memg/memg_eval.h"

namespace lcerl::env::memg {

// The action (kActionDim values in [-1, 1]) for env's current hour.
void RuleBasedAction(const MemgEnv& env, double* action);
// RuleBasedAction as a Policy over env (the obs argument is ignored); env must outlive the policy.
Policy RuleBasedPolicy(const MemgEnv& env);

}  // namespace lcerl::env::memg
