lcerl_add_test(util_test SOURCES args_test.cc latency_test.cc text_test.cc long_wait_test.cc LIBS lcerl_util)
