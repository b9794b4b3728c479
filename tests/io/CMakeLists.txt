lcerl_add_test(io_test
  SOURCES checkpoint_file_test.cc crc32c_test.cc event_file_test.cc metrics_writer_test.cc run_records_test.cc record_file_test.cc svg_chart_test.cc
  LIBS lcerl_io lcerl_test_support)
