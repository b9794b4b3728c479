# The learner's units: TD3 and SAC and their losses, the replay buffer, the embedded trainer, trainer config, SGD mutation, the
# side thread and CPU placement, the elite-transition inbox, the service's commands (learner_run).
lcerl_add_test(learner_test
  SOURCES td3_test.cc replay_buffer_test.cc embedded_trainer_test.cc trainer_config_test.cc elite_inbox_test.cc
    sgd_mutation_test.cc side_thread_test.cc learner_run_test.cc sac_test.cc
  LIBS lcerl_learner_service lcerl_allocation_counter
  TIMEOUT 180)
# learner_run_test steps real Hopper episodes.
target_compile_definitions(learner_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models")
add_dependencies(learner_test lcerl_env_models)
