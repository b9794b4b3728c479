# lcerl_nn: float32 MLPs on Eigen (forward/backward, init), Adam, Polyak updates, flat parameters, actor files.

lcerl_protoc(LCERL_NN_PROTO actor.proto)  # common/nn/actor.pb.h

lcerl_library(lcerl_nn
  mlp_shape.cc mlp.cc gemm.cc adam.cc polyak.cc malloc_tuning.cc actor_file.cc ${LCERL_NN_PROTO})
target_link_libraries(lcerl_nn PUBLIC lcerl_rng lcerl_util Eigen3::Eigen protobuf::libprotobuf)
# -fopenmp-simd: vectorisation hints (#pragma omp simd) without linking OpenMP, whose fork/join GEMM is a trap
# (perf-notes.md). -fno-math-errno lets sqrt and division vectorise in Adam.
# GCC 12's false warnings from its own AVX-512 header: x86_intrinsics.h.
target_compile_options(lcerl_nn PRIVATE -fopenmp-simd -fno-math-errno)
