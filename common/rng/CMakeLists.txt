lcerl_library(lcerl_rng rng.cc)
