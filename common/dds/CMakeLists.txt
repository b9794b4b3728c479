lcerl_library(lcerl_dds participant.cc topics.cc validate.cc wait.cc demo_samples.cc dynamic_json.cc topic_monitor.cc role_process.cc
  actor_message.cc)
target_link_libraries(lcerl_dds PUBLIC lcerl_idl lcerl_config lcerl_util lcerl_rng lcerl_nn fastrtps fastcdr)
