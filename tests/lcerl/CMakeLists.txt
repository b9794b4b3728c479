# Tests of LCERL's operators (coordinator/ driver and selection, rollout_worker/ DOPM) and the reference runner.
lcerl_add_test(lcerl_test
  SOURCES gate_and_accounting_test.cc archive_test.cc lcerl_driver_test.cc clustering_test.cc dopm_test.cc
    reference_runner_test.cc
  LIBS lcerl_reference lcerl_coordinator lcerl_rollout_worker lcerl_learner lcerl_config lcerl_nn
  TIMEOUT 180)
target_compile_definitions(lcerl_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models"
  LCERL_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
