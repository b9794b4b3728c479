#include "deploy/cli/actor_on_task.h"

#include "common/env/registry.h"
#include "common/episode/task_options.h"

namespace lcerl {

StatusOr<ActorOnTask> OpenActorOnTask(const ActorOnTaskArgs& args) {
  std::vector<std::string> overrides = args.overrides;
  if (!args.task.empty()) overrides.push_back("task.name=" + args.task);
  ActorOnTask opened;
  auto config = config::LoadRunConfig(args.config_path, overrides);
  if (!config.ok()) return config.status();
  opened.config = std::move(*config);
  const std::string task = opened.config.task().name();
  auto env = env::MakeEnv(task, episode::TaskOptionsFromConfig(opened.config.task()));
  if (!env.ok()) return env.status();
  opened.env = std::move(*env);
  auto actor = nn::LoadActor(args.actor_path);
  if (!actor.ok()) return actor.status();
  opened.actor = std::move(*actor);
  const env::TaskSpec& spec = opened.env->spec();
  if (opened.actor.shape.input_dim() != spec.obs_dim || opened.actor.shape.output_dim() != spec.action_dim)
    return Status::InvalidArgument(args.actor_path + ": actor is " + std::to_string(opened.actor.shape.input_dim()) +
                                   " -> " + std::to_string(opened.actor.shape.output_dim()) + ", task " + task +
                                   " needs " + std::to_string(spec.obs_dim) + " -> " +
                                   std::to_string(spec.action_dim));
  return opened;
}

}  // namespace lcerl
