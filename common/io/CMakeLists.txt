# lcerl_io: what a run writes for people and tools to read: TensorBoard event files (tfevents), per-role scalar
# metrics (CSV + tfevents), SVG charts, checkpoint files, and the run records (curve.csv, generations.jsonl,
# output.json: one writer and one reader each).
lcerl_protoc(LCERL_IO_PROTO tf_event.proto checkpoint.proto)  # common/io/*.pb.h
lcerl_library(lcerl_io
  crc32c.cc tfrecord.cc event_file_writer.cc event_file_reader.cc metrics_writer.cc eval_scalars.cc svg_chart.cc
  checkpoint_file.cc run_records.cc record_file.cc ${LCERL_IO_PROTO})
target_link_libraries(lcerl_io PUBLIC protobuf::libprotobuf lcerl_rng lcerl_util)
