# The role graph (docs/service.md, "Code layout"), checked on the sources: which folder's code may include which
# folder's headers. A role (learner, rollout_worker, coordinator) uses common/ and the topic types, never another
# role; each common/ library uses only the common/ libraries below it; deploy/ puts the roles together.
#   cmake -DSOURCE_DIR=<repository root> -P check_includes.cmake
# Prints each include that crosses the graph ("<file>:<line> includes <header>: <folder> may include only ...") and
# fails if there is one.

cmake_minimum_required(VERSION 3.25)  # a script run with -P sets no policies otherwise (IN_LIST)

# Longest first, so that a file's folder is the longest one that prefixes its path.
set(folders common/episode common/config common/util common/rng common/env common/dds common/nn common/io
    deploy/reference deploy/cli rollout_worker coordinator learner idl)
set(common_all common/util common/rng common/env common/nn common/io common/config common/episode common/dds)

set(may_include_common/util    common/util)
set(may_include_common/rng     common/rng)
set(may_include_common/env     common/env common/rng common/util)
set(may_include_common/nn      common/nn common/rng common/util)
set(may_include_common/io      common/io common/rng common/util)
set(may_include_common/config  common/config common/env common/rng common/util)
set(may_include_common/episode common/episode common/config common/env common/nn common/rng common/util)
set(may_include_common/dds     common/dds idl common/config common/nn common/rng common/util)
set(may_include_learner        learner ${common_all} idl)
set(may_include_rollout_worker rollout_worker ${common_all} idl)
set(may_include_coordinator    coordinator ${common_all} idl)
set(may_include_idl            idl)
set(may_include_deploy/reference deploy/reference learner rollout_worker coordinator ${common_all})
set(may_include_deploy/cli     deploy/cli deploy/reference learner rollout_worker coordinator ${common_all} idl)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_includes.cmake: pass -DSOURCE_DIR=<repository root>")
endif()

# folder_of(path out): the folder of `folders` that path lies in, or "" for none.
function(folder_of path out)
  set(${out} "" PARENT_SCOPE)
  foreach(folder IN LISTS folders)
    string(LENGTH "${folder}/" n)
    string(SUBSTRING "${path}" 0 ${n} head)
    if(head STREQUAL "${folder}/")
      set(${out} ${folder} PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

set(violations 0)
set(files_checked 0)
foreach(folder IN LISTS folders)
  file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cc)
  foreach(file IN LISTS files)
    folder_of(${file} own)
    if(NOT own STREQUAL folder)
      continue()  # a file of a longer folder inside this one: checked with that folder
    endif()
    math(EXPR files_checked "${files_checked} + 1")
    file(STRINGS ${SOURCE_DIR}/${file} lines)
    set(line_number 0)
    foreach(line IN LISTS lines)
      math(EXPR line_number "${line_number} + 1")
      if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]+\"([^\"]+)\"")
        continue()
      endif()
      set(header ${CMAKE_MATCH_1})
      folder_of(${header} target)
      if(target STREQUAL "")
        continue()  # not one of the project's folders ("lcerl.h" inside generated code, third-party headers)
      endif()
      if(NOT target IN_LIST may_include_${own})
        string(REPLACE ";" " " allowed "${may_include_${own}}")
        message(STATUS "${file}:${line_number} includes ${header}: ${own} may include only ${allowed}")
        math(EXPR violations "${violations} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()

if(files_checked EQUAL 0)
  message(FATAL_ERROR "check_includes.cmake: no sources found under ${SOURCE_DIR}")
endif()
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} include(s) cross the role graph (${files_checked} files checked)")
endif()
message(STATUS "role graph respected: ${files_checked} files checked")
