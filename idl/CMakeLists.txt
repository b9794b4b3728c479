# Topic types: generated from lcerl.idl at build time into build/idl/ (never committed).
# -replace: without it fastddsgen silently keeps stale files. -typeobject: publishes type information so that
# generic tools (lcerl-topics echo) decode samples without compiled-in types (docs/topics.md).
set(gen_dir ${CMAKE_BINARY_DIR}/idl)
set(gen_files
    ${gen_dir}/lcerl.h ${gen_dir}/lcerl.cxx
    ${gen_dir}/lcerlPubSubTypes.h ${gen_dir}/lcerlPubSubTypes.cxx
    ${gen_dir}/lcerlTypeObject.h ${gen_dir}/lcerlTypeObject.cxx)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -typeobject -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/lcerl.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcerl.idl
  COMMENT "fastddsgen idl/lcerl.idl"
  VERBATIM)
add_library(lcerl_idl STATIC ${gen_dir}/lcerl.cxx ${gen_dir}/lcerlPubSubTypes.cxx ${gen_dir}/lcerlTypeObject.cxx)
# "idl/lcerl.h" for the project's sources; "lcerl.h" for the generated files themselves.
target_include_directories(lcerl_idl PUBLIC ${CMAKE_BINARY_DIR} ${gen_dir})
# Generated code is not ours to warn about.
target_compile_options(lcerl_idl PRIVATE -w)
target_link_libraries(lcerl_idl PUBLIC fastrtps fastcdr)
# Clang in C++20 mode rejects Fast CDR 1.0's own Cdr.h once Fast DDS's TypesBase.h is also included (C++20's
# reversed operator== candidates make its Endianness comparisons ambiguous; GCC accepts them). The generated code
# is C++11, so the clang build (deploy/fuzz.sh) compiles it as C++17; the types' layout is the same.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_target_properties(lcerl_idl PROPERTIES CXX_STANDARD 17)
endif()
