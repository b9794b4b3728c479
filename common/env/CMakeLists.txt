# lcerl_env: the Gymnasium-v4 MuJoCo tasks (docs/envs.md) and the lcerl-env command.
lcerl_library(lcerl_env
  model_store.cc mujoco_env.cc registry.cc vector_env.cc
  tasks/ant.cc tasks/half_cheetah.cc tasks/hopper.cc tasks/humanoid.cc tasks/swimmer.cc tasks/walker2d.cc
  memg/memg_spec.cc memg/memg_data.cc memg/memg_env.cc memg/memg_eval.cc memg/memg_baseline.cc)
target_link_libraries(lcerl_env PUBLIC mujoco::mujoco lcerl_rng lcerl_util)
# Rewards must round as Gymnasium's numpy code does: no fused multiply-adds under -march=native.
target_compile_options(lcerl_env PRIVATE -ffp-contract=off)

# lcerl_env_render: offscreen pictures of a task's state (render/offscreen_renderer.h), for `lcerl render`.
lcerl_library(lcerl_env_render render/offscreen_renderer.cc)
target_link_libraries(lcerl_env_render PUBLIC lcerl_env PRIVATE PkgConfig::EGL)

# The shipped models, copied at build time next to the binaries: build/share/lcerl/models/ (see model_store.h).
set(LCERL_MODELS ant half_cheetah hopper humanoid swimmer walker2d)
set(LCERL_MODEL_OUT_DIR ${CMAKE_BINARY_DIR}/share/lcerl/models)
set(model_outputs)
foreach(model ${LCERL_MODELS})
  add_custom_command(
    OUTPUT ${LCERL_MODEL_OUT_DIR}/${model}.xml
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCERL_MODEL_OUT_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/models/${model}.xml ${LCERL_MODEL_OUT_DIR}/${model}.xml
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/${model}.xml
    COMMENT "Copying model ${model}.xml")
  list(APPEND model_outputs ${LCERL_MODEL_OUT_DIR}/${model}.xml)
endforeach()
add_custom_target(lcerl_env_models ALL DEPENDS ${model_outputs})
add_dependencies(lcerl_env lcerl_env_models)
install(FILES ${model_outputs} DESTINATION share/lcerl/models)

add_executable(lcerl-env cli/main.cc cli/format.cc cli/list.cc cli/rollout.cc cli/bench.cc cli/check_model.cc)
target_link_libraries(lcerl-env PRIVATE lcerl_env lcerl_util)
target_compile_options(lcerl-env PRIVATE -ffp-contract=off)
install(TARGETS lcerl-env RUNTIME DESTINATION bin)
