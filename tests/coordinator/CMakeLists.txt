# coordinator/: the service's units that need no DDS participant (task scheduler, service.json), and
# ServiceMetrics (run_metrics.h) on its own: every role's files read back, CRCs checked.
lcerl_add_test(coordinator_test SOURCES task_scheduler_test.cc service_report_test.cc LIBS lcerl_coordinator)
lcerl_add_test(run_metrics_test SOURCES run_metrics_test.cc LIBS lcerl_coordinator_service)
