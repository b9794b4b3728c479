# deploy/cli: `lcerl report` and its statistics (cli_test, single process), and the commands run as a user runs
# them: `lcerl train` with the one-host launcher, eval, resume after kill -9, sweep.
lcerl_add_test(cli_test SOURCES report_test.cc rank_sum_test.cc statistics_test.cc state_density_test.cc
  LIBS lcerl_report lcerl_test_support)

lcerl_add_test(launcher_test SOURCES launcher_test.cc TIMEOUT 240 MULTI_PROCESS)
add_dependencies(launcher_test lcerl lcerl-coordinator lcerl-learner lcerl-worker lcerl-topics)
lcerl_add_test(eval_test SOURCES eval_test.cc LIBS lcerl_config lcerl_test_support TIMEOUT 240)
add_dependencies(eval_test lcerl)
lcerl_add_test(resume_test SOURCES resume_test.cc LIBS lcerl_io lcerl_learner lcerl_coordinator_service TIMEOUT 300 MULTI_PROCESS)
add_dependencies(resume_test lcerl lcerl-coordinator lcerl-learner lcerl-worker)
lcerl_add_test(sweep_test SOURCES sweep_test.cc TIMEOUT 300 MULTI_PROCESS)
add_dependencies(sweep_test lcerl)
# `lcerl render`: its videos decoded again with FFmpeg's libraries.
lcerl_add_test(render_test SOURCES render_test.cc LIBS lcerl_nn lcerl_rng PkgConfig::LIBAV TIMEOUT 120)
add_dependencies(render_test lcerl)
# report.html rendered by headless Chromium (a test-only dependency that deploy/test.sh installs).
lcerl_add_test(report_html_test SOURCES report_html_test.cc LIBS lcerl_report PkgConfig::LIBAV TIMEOUT 120)
