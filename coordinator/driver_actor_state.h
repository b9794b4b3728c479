// A DriverActor in a driver's checkpoint (DriverActorState, lcerl_driver_state.proto), and the check every driver
// makes of a restored one: a checkpoint's CRC says its bytes are the ones written, not that they make sense.
#pragma once

#include <cstddef>
#include <string>

#include "common/util/status.h"
#include "coordinator/driver_ports.h"
#include "coordinator/lcerl_driver_state.pb.h"

namespace lcerl::coordinator {

void ActorToState(const DriverActor& actor, DriverActorState* out);  // id, fitness, params
DriverActor ActorOfState(const DriverActorState& state);

// Corruption "<what> has N parameters, the network M", "<what> has fitness X" or "<what>: parameter i is X" unless
// the actor has actor_size parameters, all finite, and a finite fitness.
Status CheckActorState(const DriverActorState& state, size_t actor_size, const std::string& what);

}  // namespace lcerl::coordinator
