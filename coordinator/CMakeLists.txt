# lcerl_coordinator: the control-flow units of Algorithm 1 (late-start gate, step accounting, archive, clustering
# selection, elite set, output choice). Plain data in and out: called by the reference runner and the DDS service.
add_library(lcerl_coordinator STATIC
  late_start_gate.cc archive.cc clustering.cc elite_selection.cc output_choice.cc run_records.cc
  generation_selection.cc)
target_link_libraries(lcerl_coordinator PUBLIC lcerl_nn lcerl_config lcerl_rng lcerl_util)
target_compile_options(lcerl_coordinator PRIVATE -Wno-maybe-uninitialized)

# The role process (docs/architecture.md).
add_library(lcerl_coordinator_service STATIC coordinator_service.cc)
target_link_libraries(lcerl_coordinator_service PUBLIC lcerl_coordinator lcerl_dds)
add_executable(lcerl-coordinator lcerl_coordinator_main.cc)
target_link_libraries(lcerl-coordinator PRIVATE lcerl_coordinator_service)
