lcerl_add_test(launcher_test SOURCES launcher_test.cc TIMEOUT 240)
add_dependencies(launcher_test lcerl lcerl-coordinator lcerl-learner lcerl-worker)
lcerl_add_test(eval_test SOURCES eval_test.cc LIBS lcerl_config TIMEOUT 240)
add_dependencies(eval_test lcerl)
