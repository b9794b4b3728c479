# lcerl: Late-start Clustering Evolutionary RL as a distributed actor-learner service over DDS.
cmake_minimum_required(VERSION 3.25)
project(lcerl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# -march=native by default: the learner's GEMMs are the hot path (docs/performance.md).
# LCERL_PORTABLE=ON builds binaries that run on any x86-64 (e.g. for a heterogeneous worker fleet).
option(LCERL_PORTABLE "Build without -march=native" OFF)
if(NOT LCERL_PORTABLE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Status and StatusOr are [[nodiscard]]: a dropped result is an error, not a warning.
add_compile_options(-Werror=unused-result)
# GCC 12 warns -Wrestrict inside libstdc++ for `"literal" + std::string` once inlined (GCC bug 105329, a false
# positive fixed in GCC 13): the overlap it reports is of sizes above 2^63. Off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# LCERL_SANITIZE=address,undefined or thread: every target built with those sanitizers (deploy/sanitize.sh).
set(LCERL_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize= (empty: none)")
if(LCERL_SANITIZE)
  add_compile_options(-fsanitize=${LCERL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LCERL_SANITIZE})
endif()

# LCERL_FUZZ=ON (clang only; deploy/fuzz.sh): coverage instrumentation for libFuzzer everywhere, and the targets of
# tests/fuzz built as fuzzers instead of corpus replays.
option(LCERL_FUZZ "Build tests/fuzz as libFuzzer binaries (clang)" OFF)
if(LCERL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LCERL_FUZZ needs clang (CXX=clang++ CC=clang), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
# Debian's libmujoco-dev 2.2.2 exports include paths of packages it does not depend on (/usr/include/libqhull_r
# and others); CMake refuses missing include dirs, so keep only those that exist. MuJoCo's public headers need none.
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_existing_includes)
foreach(dir IN LISTS mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND mujoco_existing_includes "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
# `lcerl render` (docs/render.md): MuJoCo's renderer in a display-less EGL context (Mesa) and FFmpeg's encoders.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)

find_program(FASTDDSGEN fastddsgen REQUIRED)

# lcerl_library(name source...): one of the project's static libraries. Sources include each other as
# "common/util/status.h", "learner/td3.h", ... from the repository root, and generated code as "idl/lcerl.h" or
# "learner/learner_state.pb.h" from the build tree. Those two roots are each library's usage requirement (PUBLIC), not
# a global setting: an executable or test sees the project's headers only through the libraries it links. Which
# folder may include which is checked by the test Architecture.IncludesFollowTheRoleGraph (tests/architecture).
function(lcerl_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
endfunction()

# The version a run records (launches.jsonl): the project version and, in a git checkout, `git describe`.
set(LCERL_VERSION_STRING ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE LCERL_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(LCERL_GIT_DESCRIBE)
    set(LCERL_VERSION_STRING "${PROJECT_VERSION}+${LCERL_GIT_DESCRIBE}")
  endif()
endif()
# Given to the one source that uses it (deploy/CMakeLists.txt), so a new version rebuilds one file.

enable_testing()

# protoc with the repository root as import path: "common/io/checkpoint.pb.h" under the build tree, and protos may
# import each other by repository path (protobuf_generate would put each .proto's own directory first and emit
# bare "x.pb.h" names). Appends the generated .pb.cc files to out_var.
function(lcerl_protoc out_var)
  set(sources ${${out_var}})
  foreach(proto ${ARGN})
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${proto})
    string(REGEX REPLACE "\\.proto$" "" stem ${rel})
    add_custom_command(
      OUTPUT ${CMAKE_BINARY_DIR}/${stem}.pb.cc ${CMAKE_BINARY_DIR}/${stem}.pb.h
      COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/${rel}
      DEPENDS ${CMAKE_SOURCE_DIR}/${rel} protobuf::protoc
      COMMENT "protoc ${rel}"
      VERBATIM)
    list(APPEND sources ${CMAKE_BINARY_DIR}/${stem}.pb.cc)
  endforeach()
  set(${out_var} ${sources} PARENT_SCOPE)
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(rollout_worker)
add_subdirectory(coordinator)
add_subdirectory(deploy)
add_subdirectory(tests)
