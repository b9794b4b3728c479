// Sample validation: what a reader checks before handing a sample to role code. A malformed sample
// (sizes that disagree, non-finite numbers) gets an InvalidArgument naming the field; it is then counted and
// logged by the reader, never passed on. One overload per topic type.
#pragma once

#include <cstdint>
#include <vector>

#include "common/util/status.h"
#include "idl/lcerl.h"

namespace lcerl::dds {

// Number of parameters of an MLP with these layer sizes (each layer: in*out weights + out biases).
uint64_t ParameterCount(const std::vector<uint32_t>& layer_sizes);

Status Validate(const msg::ActorWeights& m);
Status Validate(const msg::TransitionBatch& m);
Status Validate(const msg::Task& m);
Status Validate(const msg::TaskResult& m);
Status Validate(const msg::StateSampleRequest& m);
Status Validate(const msg::StateSampleReply& m);
Status Validate(const msg::SgdChildRequest& m);
Status Validate(const msg::LearnerCommand& m);
Status Validate(const msg::LearnerReport& m);
Status Validate(const msg::RunControl& m);
Status Validate(const msg::LearnerStatus& m);
Status Validate(const msg::WorkerStatus& m);
Status Validate(const msg::CoordinatorStatus& m);

}  // namespace lcerl::dds
