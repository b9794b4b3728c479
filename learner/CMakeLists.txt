# lcerl_learner: TD3/DDPG and SAC, the replay buffer, evaluation, and the embedded (single-process) trainer.
lcerl_protoc(LCERL_LEARNER_PROTO learner_state.proto)  # learner/learner_state.pb.h
lcerl_library(lcerl_learner
  replay_buffer.cc two_lane_executor.cc network_state.cc trained_critic.cc td3_losses.cc td3.cc sac_losses.cc sac.cc
  embedded_trainer.cc trainer_config.cc
  personal_buffer.cc state_sampling.cc sgd_mutation.cc cemrl_gradient.cc rl_trainer.cc side_thread.cc cpu_affinity.cc ${LCERL_LEARNER_PROTO})
target_link_libraries(lcerl_learner PUBLIC lcerl_episode lcerl_nn lcerl_env lcerl_config lcerl_io lcerl_rng lcerl_util Threads::Threads)

# The role process (docs/service.md).
# elite_inbox.cc: the exactly-once intake of elite transitions; learner_run.cc: what each coordinator command does
# to the trainer and j (both plain data over the IDL types, no DDS calls).
lcerl_library(lcerl_learner_service learner_service.cc learner_run.cc elite_inbox.cc)
target_link_libraries(lcerl_learner_service PUBLIC lcerl_learner lcerl_dds)
add_executable(lcerl-learner lcerl_learner_main.cc)
target_link_libraries(lcerl-learner PRIVATE lcerl_learner_service)
