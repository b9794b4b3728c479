# env: the Gymnasium-v4 tasks (common/env). The tests find the built models through LCERL_MODEL_DIR.
lcerl_add_test(env_test
  SOURCES env_test.cc
  LIBS lcerl_env lcerl_allocation_counter
  TIMEOUT 120)
target_compile_definitions(env_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models")
add_dependencies(env_test lcerl_env_models)

# MEMG-v0 (common/env/memg): balances, projection, cost formulas, CSV loader, generator, test-split evaluation.
lcerl_add_test(memg_test
  SOURCES memg_test.cc
  LIBS lcerl_env lcerl_config
  TIMEOUT 60)

# lcerl-env's commands, run as a user runs them.
lcerl_add_test(env_cli_test SOURCES env_cli_test.cc TIMEOUT 60)
add_dependencies(env_cli_test lcerl-env lcerl_env_models)
