# Tests of common/nn and learner/ (learner tests live here too: tests/CMakeLists.txt adds only this folder).
lcerl_add_test(nn_test
  SOURCES mlp_test.cc gemm_test.cc adam_test.cc actor_file_test.cc replay_buffer_test.cc td3_test.cc embedded_trainer_test.cc
    trainer_config_test.cc
  LIBS lcerl_learner lcerl_nn
  TIMEOUT 180)
target_compile_options(nn_test PRIVATE -Wno-maybe-uninitialized)
