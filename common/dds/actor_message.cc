#include "common/dds/actor_message.h"

#include "common/dds/validate.h"
#include "common/nn/flat_params.h"

namespace lcerl::dds {
namespace {

std::vector<uint32_t> LayerSizes(const nn::MlpShape& shape) {
  return std::vector<uint32_t>(shape.sizes.begin(), shape.sizes.end());
}

StatusOr<WireActor> Make(uint64_t id, uint64_t version, const std::string& origin, int64_t parent_id,
                         uint32_t layout_version, const std::vector<uint32_t>& sizes, float max_action,
                         const std::vector<float>& params) {
  if (layout_version != nn::kFlatParamsLayoutVersion)
    return Status::InvalidArgument("actor layout version " + std::to_string(layout_version) + ", expected " +
                                   std::to_string(nn::kFlatParamsLayoutVersion));
  if (sizes.size() < 2 || params.size() != ParameterCount(sizes))
    return Status::InvalidArgument("actor parameters do not match its layer sizes");
  WireActor actor;
  actor.id = id;
  actor.version = version;
  actor.origin = origin;
  actor.parent_id = parent_id;
  std::vector<int> hidden(sizes.begin() + 1, sizes.end() - 1);
  actor.shape = nn::ActorShape(static_cast<int>(sizes.front()), static_cast<int>(sizes.back()), max_action, hidden);
  actor.params = params;
  return actor;
}

}  // namespace

StatusOr<WireActor> FromMessage(const msg::ActorWeights& m) {
  return Make(m.actor_id(), m.version(), m.origin(), m.parent_id(), m.layout_version(), m.layer_sizes(),
              m.max_action(), m.parameters());
}

StatusOr<WireActor> ActorOfTask(const msg::Task& m) {
  return Make(m.actor_id(), m.actor_version(), m.actor_origin(), m.actor_parent_id(), m.actor_layout_version(),
              m.actor_layer_sizes(), m.actor_max_action(), m.actor_parameters());
}

StatusOr<WireActor> ActorOfResult(const msg::TaskResult& m) {
  return Make(m.actor_id(), 0, m.actor_origin(), m.actor_parent_id(), m.actor_layout_version(),
              m.actor_layer_sizes(), m.actor_max_action(), m.actor_parameters());
}

msg::ActorWeights ToMessage(const std::string& run_id, const WireActor& actor) {
  msg::ActorWeights m;
  m.run_id(run_id);
  m.actor_id(actor.id);
  m.version(actor.version);
  m.origin(actor.origin);
  m.parent_id(actor.parent_id);
  m.layout_version(nn::kFlatParamsLayoutVersion);
  m.layer_sizes(LayerSizes(actor.shape));
  m.max_action(actor.shape.max_action);
  m.parameters(actor.params);
  return m;
}

void SetTaskActor(const WireActor& actor, msg::Task* task) {
  task->actor_id(actor.id);
  task->actor_version(actor.version);
  task->actor_origin(actor.origin);
  task->actor_parent_id(actor.parent_id);
  task->actor_layout_version(nn::kFlatParamsLayoutVersion);
  task->actor_layer_sizes(LayerSizes(actor.shape));
  task->actor_max_action(actor.shape.max_action);
  task->actor_parameters(actor.params);
}

void SetResultActor(const WireActor& actor, msg::TaskResult* result) {
  result->actor_id(actor.id);
  result->actor_origin(actor.origin);
  result->actor_parent_id(actor.parent_id);
  result->actor_layout_version(nn::kFlatParamsLayoutVersion);
  result->actor_layer_sizes(LayerSizes(actor.shape));
  result->actor_max_action(actor.shape.max_action);
  result->actor_parameters(actor.params);
}

}  // namespace lcerl::dds
