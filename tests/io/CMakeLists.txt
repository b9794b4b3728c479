# common/io (tfevents, metrics, SVG) and `lcerl report` with its statistics (deploy/cli, library lcerl_report).
lcerl_add_test(io_test
  SOURCES crc32c_test.cc event_file_test.cc metrics_writer_test.cc run_records_test.cc svg_chart_test.cc rank_sum_test.cc
    report_test.cc
    statistics_test.cc xml_check.cc
  LIBS lcerl_report lcerl_io lcerl_config lcerl_util)
