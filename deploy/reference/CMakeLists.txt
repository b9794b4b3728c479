# lcerl_reference: the sequential reference run of Algorithm 1 over the three role libraries (docs/lcerl.md).
lcerl_protoc(LCERL_REFERENCE_PROTO reference_state.proto)  # deploy/reference/reference_state.pb.h
lcerl_library(lcerl_reference reference_runner.cc ${LCERL_REFERENCE_PROTO})
target_link_libraries(lcerl_reference PUBLIC lcerl_coordinator lcerl_rollout_worker lcerl_learner lcerl_config
  lcerl_env lcerl_nn lcerl_io lcerl_util spdlog::spdlog)
