#include "coordinator/driver_actor_state.h"

#include <cmath>

#include "common/util/finite.h"
#include "common/util/text.h"

namespace lcerl::coordinator {

void ActorToState(const DriverActor& actor, DriverActorState* out) {
  out->set_id(actor.id);
  out->set_fitness(actor.fitness);
  out->mutable_params()->Assign(actor.params.begin(), actor.params.end());
}

DriverActor ActorOfState(const DriverActorState& state) {
  return {state.id(), state.fitness(), std::vector<float>(state.params().begin(), state.params().end())};
}

Status CheckActorState(const DriverActorState& state, size_t actor_size, const std::string& what) {
  if (state.params_size() != static_cast<int>(actor_size))
    return Status::Corruption(what + " has " + std::to_string(state.params_size()) + " parameters, the network " +
                              std::to_string(actor_size));
  if (!std::isfinite(state.fitness())) return Status::Corruption(what + " has fitness " + NumberText(state.fitness()));
  if (int64_t i = FirstNonFinite(state.params().data(), state.params_size()); i >= 0)
    return Status::Corruption(what + ": parameter " + std::to_string(i) + " is " + NumberText(state.params(i)));
  return Status::OK();
}

}  // namespace lcerl::coordinator
