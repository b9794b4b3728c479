include(GoogleTest)

# lcerl_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [TIMEOUT seconds] [MULTI_PROCESS])
# MULTI_PROCESS: the tests start whole runs (coordinator, learner, workers); ctest runs no two of them at once,
# since two such runs on 2 cores starve each other's heartbeats and leases.
# One GoogleTest executable in build/bin/tests/, each TEST registered with ctest on its own.
function(lcerl_add_test name)
  cmake_parse_arguments(ARG "MULTI_PROCESS" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # Tests include their shared helpers as "tests/support/...".
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
  # Where tests find the project's binaries and sources (e.g. deploy/configs); an environment variable of the
  # same name overrides each at run time.
  target_compile_definitions(${name} PRIVATE LCERL_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                             LCERL_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(ARG_MULTI_PROCESS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} RESOURCE_LOCK lcerl_runs)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

# Helpers shared by several test binaries (headers in tests/support; xml_check.cc compiled once).
add_library(lcerl_test_support STATIC support/xml_check.cc)
target_include_directories(lcerl_test_support PUBLIC ${CMAKE_SOURCE_DIR})
# The counting operator new (support/allocation_counter.h), for the binaries that check a hot path allocates nothing.
add_library(lcerl_allocation_counter STATIC support/allocation_counter.cc)
target_include_directories(lcerl_allocation_counter PUBLIC ${CMAKE_SOURCE_DIR})

# One folder per source folder: tests/<folder> holds the tests of <folder>'s code (common/<x> -> tests/<x>,
# deploy/cli -> tests/cli, deploy/reference -> tests/reference). Whole multi-role runs: tests/service, tests/cli.
add_subdirectory(architecture)
add_subdirectory(util)
add_subdirectory(rng)
add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(env)
add_subdirectory(nn)
add_subdirectory(io)
add_subdirectory(learner)
add_subdirectory(rollout_worker)
add_subdirectory(coordinator)
add_subdirectory(reference)
add_subdirectory(service)
add_subdirectory(interop)
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(fuzz)
