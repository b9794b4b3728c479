# The sequential reference run of Algorithm 1 (in process, real MuJoCo): determinism, records, checkpoints, resume.
lcerl_add_test(reference_test SOURCES reference_runner_test.cc LIBS lcerl_reference TIMEOUT 180)
target_compile_definitions(reference_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models")
add_dependencies(reference_test lcerl_env_models)
