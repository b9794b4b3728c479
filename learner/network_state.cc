#include "learner/network_state.h"

#include "common/util/finite.h"
#include "common/util/text.h"

namespace lcerl::learner {

void SaveAdam(const nn::Adam& adam, io::AdamMoments* out) {
  out->mutable_m()->Assign(adam.first_moment().begin(), adam.first_moment().end());
  out->mutable_v()->Assign(adam.second_moment().begin(), adam.second_moment().end());
  out->set_steps(adam.steps());
}

Status RestoreAdam(const io::AdamMoments& in, const std::string& what, nn::Adam* adam) {
  if (int64_t i = FirstNonFinite(in.m().data(), in.m().size()); i >= 0)
    return Status::Corruption(what + ": first moment " + std::to_string(i) + " is " + NumberText(in.m(i)));
  if (int64_t i = FirstNonFinite(in.v().data(), in.v().size(), /*non_negative=*/true); i >= 0)
    return Status::Corruption(what + ": second moment " + std::to_string(i) + " is " + NumberText(in.v(i)));
  Status s = adam->Restore(std::vector<float>(in.m().begin(), in.m().end()),
                           std::vector<float>(in.v().begin(), in.v().end()), in.steps());
  return s.ok() ? s : Status::InvalidArgument(what + ": " + s.message());
}

Status RestoreParams(const google::protobuf::RepeatedField<float>& in, const std::string& what,
                     std::vector<float>* params) {
  if (static_cast<size_t>(in.size()) != params->size())
    return Status::InvalidArgument(what + ": " + std::to_string(in.size()) + " values, this network has " +
                                   std::to_string(params->size()));
  if (int64_t i = FirstNonFinite(in.data(), in.size()); i >= 0)
    return Status::Corruption(what + ": parameter " + std::to_string(i) + " is " + NumberText(in[i]));
  params->assign(in.begin(), in.end());
  return Status::OK();
}

}  // namespace lcerl::learner
