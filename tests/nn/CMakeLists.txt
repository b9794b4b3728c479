lcerl_add_test(nn_test SOURCES mlp_test.cc gemm_test.cc adam_test.cc actor_file_test.cc LIBS lcerl_nn TIMEOUT 180)
