# Fuzz targets (docs/testing.md, "Fuzzing"): one per parser of outside input, each defining LLVMFuzzerTestOneInput.
# Ordinary build: each is a corpus replay, the ctest test fuzz_corpus.<target>, which runs every file of
# corpus/<target>/ (the seeds and every crash input found since) through the target once.
# LCERL_FUZZ=ON (clang, deploy/fuzz.sh): each is a libFuzzer binary, bin/fuzz/<target>.
function(lcerl_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(LCERL_FUZZ)
    set(binary ${name})
    add_executable(${binary} ${name}.cc)
    target_link_options(${binary} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${binary} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/fuzz)
  else()
    set(binary ${name}_replay)
    add_executable(${binary} ${name}.cc corpus_replay_main.cc)
    set_target_properties(${binary} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
    add_test(NAME fuzz_corpus.${name} COMMAND ${binary} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES TIMEOUT 120)
  endif()
  target_link_libraries(${binary} PRIVATE ${ARG_LIBS})
  target_include_directories(${binary} PRIVATE ${CMAKE_SOURCE_DIR})
endfunction()

lcerl_fuzz_target(config_fuzz LIBS lcerl_config)
lcerl_fuzz_target(actor_fuzz LIBS lcerl_nn)
lcerl_fuzz_target(memg_csv_fuzz LIBS lcerl_env)
lcerl_fuzz_target(tfevents_fuzz LIBS lcerl_io)
lcerl_fuzz_target(checkpoint_fuzz LIBS lcerl_io)
lcerl_fuzz_target(dds_sample_fuzz LIBS lcerl_dds)

# The seed corpus of dds_sample_fuzz is generated (a CDR payload is not written by hand): make_dds_corpus DIR.
if(NOT LCERL_FUZZ)
  add_executable(make_dds_corpus make_dds_corpus.cc)
  target_link_libraries(make_dds_corpus PRIVATE lcerl_dds)
  set_target_properties(make_dds_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/tests)
endif()
