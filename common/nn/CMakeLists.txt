# lcerl_nn: float32 MLPs on Eigen (forward/backward, init), Adam, Polyak updates, flat parameters, actor files.

# protoc with the repository root as import path, so the header is "common/nn/actor.pb.h" under the build tree
# (protobuf_generate would put the directory of the .proto first and emit a bare "actor.pb.h").
set(LCERL_NN_PROTO_OUT ${CMAKE_BINARY_DIR}/common/nn)
add_custom_command(
  OUTPUT ${LCERL_NN_PROTO_OUT}/actor.pb.cc ${LCERL_NN_PROTO_OUT}/actor.pb.h
  COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/actor.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/actor.proto protobuf::protoc
  COMMENT "protoc common/nn/actor.proto"
  VERBATIM)

add_library(lcerl_nn STATIC
  mlp_shape.cc mlp.cc gemm.cc adam.cc polyak.cc malloc_tuning.cc actor_file.cc ${LCERL_NN_PROTO_OUT}/actor.pb.cc)
target_link_libraries(lcerl_nn PUBLIC lcerl_rng lcerl_util Eigen3::Eigen protobuf::libprotobuf)
# -fopenmp-simd: vectorisation hints (#pragma omp simd) without linking OpenMP, whose fork/join GEMM is a trap
# (perf-notes.md). -fno-math-errno lets sqrt and division vectorise in Adam. GCC 12's AVX-512 intrinsics inside
# Eigen trip -Wmaybe-uninitialized falsely.
target_compile_options(lcerl_nn PRIVATE -fopenmp-simd -fno-math-errno -Wno-maybe-uninitialized)
