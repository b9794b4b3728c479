# The coordinator service's units that need no DDS: the task scheduler and service.json.
lcerl_add_test(coordinator_test SOURCES task_scheduler_test.cc service_report_test.cc LIBS lcerl_coordinator)
