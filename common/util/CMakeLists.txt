lcerl_library(lcerl_util status.cc log.cc args.cc latency.cc long_wait.cc text.cc)
target_link_libraries(lcerl_util PUBLIC spdlog::spdlog fmt::fmt Threads::Threads)
