# Front commands that are not one role: the DDS monitor (and, later, the `lcerl` launcher).
add_executable(lcerl-topics cli/lcerl_topics_main.cc)
target_link_libraries(lcerl-topics PRIVATE lcerl_dds lcerl_util)
add_subdirectory(reference)
