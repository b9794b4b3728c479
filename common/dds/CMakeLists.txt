lcerl_library(lcerl_dds participant.cc topics.cc validate.cc wait.cc demo_samples.cc dynamic_json.cc topic_monitor.cc role_process.cc
  actor_message.cc fastdds_log.cc pki.cc security_identity.cc security_setup.cc)
# OpenSSL: already Fast DDS's own dependency (its security plugins); here for `lcerl security` and the checks of
# security_identity.h. libssl-dev comes with libfastrtps-dev.
find_package(OpenSSL REQUIRED)
target_link_libraries(lcerl_dds PUBLIC lcerl_idl lcerl_config lcerl_util lcerl_rng lcerl_nn fastrtps fastcdr
  PRIVATE OpenSSL::Crypto)
