# lcerl_rollout_worker: what a rollout worker computes: episodes of an actor on a task (fitness, elite episodes),
# DOPM and the plain proximal mutation. Plain data in and out: called by the reference runner and the DDS service.
lcerl_library(lcerl_rollout_worker dopm.cc generation_tasks.cc)
target_link_libraries(lcerl_rollout_worker PUBLIC lcerl_episode lcerl_nn lcerl_env lcerl_config lcerl_rng lcerl_util)

# The role process (docs/service.md).
lcerl_library(lcerl_worker_service worker_service.cc)
target_link_libraries(lcerl_worker_service PUBLIC lcerl_rollout_worker lcerl_dds)
add_executable(lcerl-worker lcerl_worker_main.cc)
target_link_libraries(lcerl-worker PRIVATE lcerl_worker_service)
