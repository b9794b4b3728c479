lcerl_add_test(launcher_test SOURCES launcher_test.cc TIMEOUT 240)
add_dependencies(launcher_test lcerl lcerl-coordinator lcerl-learner lcerl-worker)
