# Front commands that are not one role: the DDS monitor and `lcerl` (train, with the one-host launcher; sweep;
# config; eval; report).
add_executable(lcerl-topics cli/lcerl_topics_main.cc)
target_link_libraries(lcerl-topics PRIVATE lcerl_dds lcerl_util)
add_subdirectory(reference)

# lcerl_report: `lcerl report` and its statistics (also linked by the tests), and the sweep plan's message.
lcerl_protoc(LCERL_SWEEP_PROTO cli/sweep_plan.proto)  # deploy/cli/sweep_plan.pb.h
lcerl_library(lcerl_report cli/report.cc cli/rank_sum.cc cli/statistics.cc cli/state_density.cc ${LCERL_SWEEP_PROTO})
target_link_libraries(lcerl_report PUBLIC lcerl_io lcerl_config lcerl_rng lcerl_util)

# lcerl_render: `lcerl render` (offscreen MuJoCo frames into an MP4 or GIF) and the video writer.
lcerl_library(lcerl_render cli/render_command.cc cli/video_writer.cc cli/actor_on_task.cc)
target_link_libraries(lcerl_render PUBLIC lcerl_env_render lcerl_episode lcerl_config lcerl_env lcerl_nn lcerl_util
  PkgConfig::LIBAV)

set_source_files_properties(cli/lcerl_main.cc PROPERTIES COMPILE_DEFINITIONS "LCERL_VERSION=\"${LCERL_VERSION_STRING}\"")
add_executable(lcerl cli/lcerl_main.cc cli/launcher.cc cli/sweep.cc cli/memg_eval_command.cc cli/eval_command.cc
  cli/security_command.cc)
target_link_libraries(lcerl PRIVATE lcerl_render lcerl_report lcerl_reference lcerl_learner lcerl_episode lcerl_dds lcerl_config
  lcerl_env lcerl_nn lcerl_io lcerl_util)
