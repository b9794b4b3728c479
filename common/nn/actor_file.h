// Saving and loading an actor (shape + flat parameters) as a binary ActorFile protobuf (common/nn/actor.proto).
// Load returns Corruption naming the file if it does not parse, has another layout version, an invalid shape, or
// a parameter count that does not match the shape (a truncated file); IOError if it cannot be read.
#pragma once

#include <string>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/util/status.h"

namespace lcerl::nn {

struct ActorSnapshot {
  MlpShape shape;
  std::vector<float> params;  // ParamCount(shape) values, flat layout
};

Status SaveActor(const std::string& path, const MlpShape& shape, const float* params);
StatusOr<ActorSnapshot> LoadActor(const std::string& path);

// The same as bytes, for DDS payloads and tests.
std::string SerializeActor(const MlpShape& shape, const float* params);
StatusOr<ActorSnapshot> ParseActor(const std::string& bytes, const std::string& source_name);

}  // namespace lcerl::nn
