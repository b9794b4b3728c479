# common/io (tfevents, metrics, SVG) and `lcerl report` (deploy/cli/report.cc, rank_sum.cc: compiled in here too,
# since they are part of the lcerl executable rather than a library).
lcerl_add_test(io_test
  SOURCES crc32c_test.cc event_file_test.cc metrics_writer_test.cc svg_chart_test.cc rank_sum_test.cc report_test.cc
    xml_check.cc
    ${CMAKE_SOURCE_DIR}/deploy/cli/report.cc ${CMAKE_SOURCE_DIR}/deploy/cli/rank_sum.cc
  LIBS lcerl_io lcerl_config lcerl_util)
