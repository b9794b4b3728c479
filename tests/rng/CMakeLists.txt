lcerl_add_test(rng_test SOURCES rng_test.cc LIBS lcerl_rng)
