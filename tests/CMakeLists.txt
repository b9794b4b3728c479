include(GoogleTest)

# lcerl_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [TIMEOUT seconds])
# One GoogleTest executable in build/bin/tests/, each TEST registered with ctest on its own.
function(lcerl_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT}
                       ENVIRONMENT "LCERL_BIN_DIR=${CMAKE_BINARY_DIR}/bin;LCERL_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

add_subdirectory(util)
add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(env)
add_subdirectory(nn)
add_subdirectory(bench)
