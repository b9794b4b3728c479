# lcerl_coordinator: Algorithm 1's driver (lcerl_driver.h: the loop and a generation's steps, over ports) and its
# control-flow units (late-start gate, step accounting, archive, clustering selection, elite set, output choice).
# Plain data in and out: the reference runner and the DDS service implement the ports. The service's own units
# with no DDS in them: the task scheduler (task_scheduler.h), the curve's rows (curve_rows.h), async mode's
# exactly-once elite check (elite_ledger.h) and service.json (service_report.h).
lcerl_protoc(LCERL_DRIVER_PROTO lcerl_driver_state.proto curve_rows_state.proto)  # coordinator/*_state.pb.h
lcerl_library(lcerl_coordinator
  late_start_gate.cc archive.cc clustering.cc elite_selection.cc output_choice.cc
  generation_selection.cc lcerl_driver.cc task_scheduler.cc curve_rows.cc elite_ledger.cc service_report.cc
  erl_operators.cc erl_epoch.cc cem.cc run_output.cc erl_driver.cc driver_ports.cc driver_actor_state.cc
  cemrl_driver.cc
  ${LCERL_DRIVER_PROTO})
target_link_libraries(lcerl_coordinator PUBLIC lcerl_nn lcerl_config lcerl_io lcerl_rng lcerl_util spdlog::spdlog
  protobuf::libprotobuf)

# The role process (docs/service.md).
# coordinator_link.cc: its DDS endpoints, task scheduling over them and what has arrived on them.
# service_ports.cc: Algorithm 1's ports over that link (what each step of a generation means in the service).
# answer_checks.cc: whether an arrived sample answers what the coordinator asked.
# run_metrics.cc: the service's metrics of every role (coordinator, learner, workers), written by the coordinator.
lcerl_protoc(LCERL_COORDINATOR_PROTO coordinator_state.proto)  # coordinator/coordinator_state.pb.h
lcerl_library(lcerl_coordinator_service coordinator_service.cc coordinator_link.cc service_ports.cc run_metrics.cc
  answer_checks.cc ${LCERL_COORDINATOR_PROTO})
target_link_libraries(lcerl_coordinator_service PUBLIC lcerl_coordinator lcerl_dds lcerl_io)
add_executable(lcerl-coordinator lcerl_coordinator_main.cc)
target_link_libraries(lcerl-coordinator PRIVATE lcerl_coordinator_service)
