// Fuzz target: actor files (final_actor.pb, common/nn/actor_file.h). An actor that parses has a valid shape,
// exactly its parameter count of finite values, and serializes to bytes that parse back to the same actor.
#include <cmath>
#include <cstdint>
#include <string>

#include "common/nn/actor_file.h"
#include "common/nn/flat_params.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  auto actor = lcerl::nn::ParseActor(bytes, "fuzz_actor.pb");
  if (!actor.ok()) return 0;
  FUZZ_CHECK(actor->shape.Validate().ok());
  FUZZ_CHECK(static_cast<int64_t>(actor->params.size()) == lcerl::nn::ParamCount(actor->shape));
  for (float p : actor->params) FUZZ_CHECK(std::isfinite(p));
  auto again = lcerl::nn::ParseActor(lcerl::nn::SerializeActor(actor->shape, actor->params.data()), "again");
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(again->params == actor->params);
  FUZZ_CHECK(again->shape.sizes == actor->shape.sizes);
  FUZZ_CHECK(again->shape.output == actor->shape.output);
  // max_action is used (and checked) only by a tanh output; a linear one may carry anything there, NaN too.
  if (actor->shape.output == lcerl::nn::OutputActivation::kTanhScaled)
    FUZZ_CHECK(again->shape.max_action == actor->shape.max_action);
  return 0;
}
