lcerl_add_test(config_test SOURCES config_test.cc LIBS lcerl_config lcerl_env)
