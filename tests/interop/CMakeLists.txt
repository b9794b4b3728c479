# Interop with another vendor's DDS: Eclipse Cyclone DDS 0.10 (Debian's cyclonedds-dev; a test-only dependency
# that deploy/setup.sh installs). Its own idlc generates the types from idl/lcerl.idl. Without Cyclone DDS the
# test is not built, and CMake says so.
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  idlc_generate(TARGET lcerl_cyclone_types FILES ${CMAKE_SOURCE_DIR}/idl/lcerl.idl WARNINGS no-implicit-extensibility)
  add_executable(cyclone_peer cyclone_peer.c)
  target_link_libraries(cyclone_peer PRIVATE lcerl_cyclone_types CycloneDDS::ddsc)
  set_target_properties(cyclone_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
  lcerl_add_test(interop_test SOURCES interop_test.cc LIBS lcerl_dds TIMEOUT 240 MULTI_PROCESS)
  add_dependencies(interop_test cyclone_peer lcerl-topics lcerl-learner lcerl-worker lcerl-coordinator)
  target_compile_definitions(interop_test PRIVATE LCERL_TEST_MODEL_DIR="${CMAKE_BINARY_DIR}/share/lcerl/models")
else()
  message(STATUS "Cyclone DDS not found: tests/interop is not built (apt-get install cyclonedds-dev)")
endif()
