# Generated code lands in build/common/config/ so that it is included as "common/config/lcerl_config.pb.h".
lcerl_library(lcerl_config config.cc memg_config.cc lcerl_config.proto)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/common/config)
protobuf_generate(TARGET lcerl_config LANGUAGE cpp PROTOC_OUT_DIR ${CMAKE_BINARY_DIR}/common/config)
target_link_libraries(lcerl_config PUBLIC protobuf::libprotobuf lcerl_util PRIVATE lcerl_env lcerl_rng)
