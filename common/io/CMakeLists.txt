# lcerl_io: what a run writes for people and tools to read: TensorBoard event files (tfevents), per-role scalar
# metrics (CSV + tfevents), SVG charts. Checkpoints will join here.
# Generated code lands in build/common/io/ so that it is included as "common/io/tf_event.pb.h".
add_library(lcerl_io STATIC
  crc32c.cc tfrecord.cc event_file_writer.cc event_file_reader.cc metrics_writer.cc eval_scalars.cc svg_chart.cc
  tf_event.proto)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/common/io)
protobuf_generate(TARGET lcerl_io LANGUAGE cpp PROTOC_OUT_DIR ${CMAKE_BINARY_DIR}/common/io)
target_link_libraries(lcerl_io PUBLIC protobuf::libprotobuf lcerl_util)
