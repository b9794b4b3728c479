add_library(lcerl_rng STATIC rng.cc)
