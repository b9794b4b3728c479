# Tests of common/nn and the TD3/DDPG learner (replay buffer, TD3, the embedded trainer); the learner service's
# units are in tests/learner.
lcerl_add_test(nn_test
  SOURCES mlp_test.cc gemm_test.cc adam_test.cc actor_file_test.cc replay_buffer_test.cc td3_test.cc embedded_trainer_test.cc
    trainer_config_test.cc
  LIBS lcerl_learner lcerl_nn
  TIMEOUT 180)
lcerl_tolerate_avx512_headers(nn_test)
