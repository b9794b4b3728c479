lcerl_add_test(util_test SOURCES rng_test.cc args_test.cc latency_test.cc LIBS lcerl_rng lcerl_util)
