# lcerl-bench: one executable, one file per subcommand (benches.h lists them).
add_executable(lcerl-bench lcerl_bench_main.cc td3_bench.cc dds_bench.cc)
target_link_libraries(lcerl-bench PRIVATE lcerl_learner lcerl_nn lcerl_util lcerl_dds)
