// A learner's networks and optimisers in a checkpoint (learner/learner_state.proto), shared by TD3 and SAC. A
// checkpoint's CRC says its bytes are the ones written, not that they make sense: the restores refuse other sizes
// (InvalidArgument) and non-finite values (Corruption), naming `what` and the first bad index.
#pragma once

#include <string>
#include <vector>

#include "common/io/checkpoint.pb.h"
#include "common/nn/adam.h"
#include "common/util/status.h"
#include "google/protobuf/repeated_field.h"

namespace lcerl::learner {

void SaveAdam(const nn::Adam& adam, io::AdamMoments* out);
Status RestoreAdam(const io::AdamMoments& in, const std::string& what, nn::Adam* adam);
Status RestoreParams(const google::protobuf::RepeatedField<float>& in, const std::string& what,
                     std::vector<float>* params);

}  // namespace lcerl::learner
