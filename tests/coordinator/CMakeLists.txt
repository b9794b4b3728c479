# The coordinator's units: Algorithm 1's driver over fake ports, the late-start gate and step accounting, the archive,
# clustering selection, the task scheduler, the curve's rows, service.json; and the service's metrics queue and answer
# checks (run_metrics_test).
lcerl_add_test(coordinator_test
  SOURCES lcerl_driver_test.cc gate_and_accounting_test.cc archive_test.cc clustering_test.cc task_scheduler_test.cc
    curve_rows_test.cc elite_ledger_test.cc service_report_test.cc
  LIBS lcerl_coordinator)
# ERL's and PDERL's population operators, the SSNE epoch's plan, ERL's driver over fake ports, and CEM-RL's sepCEM.
lcerl_add_test(erl_test SOURCES erl_operators_test.cc erl_driver_test.cc cem_test.cc cemrl_driver_test.cc LIBS lcerl_coordinator)
lcerl_add_test(run_metrics_test SOURCES run_metrics_test.cc answer_checks_test.cc LIBS lcerl_coordinator_service)
# The coordinator's DDS link, against participants of the test process standing in for a worker and the learner.
lcerl_add_test(coordinator_link_test SOURCES coordinator_link_test.cc LIBS lcerl_coordinator_service)
