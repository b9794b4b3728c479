# Multi-process tests of the distributed service: coordinator, learner and workers as separate processes on
# loopback, domains 170-199, compared with the in-process reference runner.
lcerl_add_test(service_test SOURCES service_test.cc LIBS lcerl_reference lcerl_config lcerl_dds lcerl_io TIMEOUT 480 MULTI_PROCESS)
add_dependencies(service_test lcerl-learner lcerl-worker lcerl-coordinator)
target_compile_definitions(service_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models")
