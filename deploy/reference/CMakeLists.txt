# lcerl_reference: the sequential reference run of Algorithm 1 over the three role libraries (docs/lcerl.md).
add_library(lcerl_reference STATIC reference_runner.cc)
target_link_libraries(lcerl_reference PUBLIC lcerl_coordinator lcerl_rollout_worker lcerl_learner lcerl_config
  lcerl_env lcerl_nn lcerl_io lcerl_util spdlog::spdlog)

