lcerl_add_test(validate_test SOURCES validate_test.cc command_ledger_test.cc LIBS lcerl_dds)
# Its own binary: the Fast DDS log route takes the default logger of its first call.
lcerl_add_test(fastdds_log_test SOURCES fastdds_log_test.cc LIBS lcerl_dds)
# Multi-process tests start build/bin/lcerl-topics.
lcerl_add_test(dds_test SOURCES dds_test.cc LIBS lcerl_dds TIMEOUT 180)
add_dependencies(dds_test lcerl-topics lcerl-learner lcerl-worker lcerl-coordinator)
# DDS Security: real secured participants (domains 151-153) and the files `lcerl security init` makes.
lcerl_add_test(security_test SOURCES security_test.cc LIBS lcerl_dds TIMEOUT 180)
