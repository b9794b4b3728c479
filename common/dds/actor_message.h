// Actors on the wire: the one conversion between an actor network (nn::MlpShape + flat parameters, common/nn) and
// the actor fields of the topic types (msg::ActorWeights, and the actor_* fields of msg::Task and msg::TaskResult).
// Every role converts through these, so a shape or layout mismatch is caught in one place. An actor on the wire is
// always an MLP with a max_action * tanh output (nn::ActorShape). Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/util/status.h"
#include "idl/lcerl.h"

namespace lcerl::dds {

// The plain form of an actor on the wire.
struct WireActor {
  uint64_t id = 0;
  uint64_t version = 0;
  std::string origin;    // vocabulary.h origin::
  int64_t parent_id = -1;
  nn::MlpShape shape;
  std::vector<float> params;
};

// InvalidArgument when the layout version is not common/nn's or the sizes disagree (samples were validated, so
// this only fires for a peer built with another layout).
StatusOr<WireActor> FromMessage(const msg::ActorWeights& m);
StatusOr<WireActor> ActorOfTask(const msg::Task& m);
StatusOr<WireActor> ActorOfResult(const msg::TaskResult& m);

msg::ActorWeights ToMessage(const std::string& run_id, const WireActor& actor);
void SetTaskActor(const WireActor& actor, msg::Task* task);
void SetResultActor(const WireActor& actor, msg::TaskResult* result);

}  // namespace lcerl::dds
