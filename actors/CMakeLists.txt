# actors: the paper's three MuJoCo environments, offscreen rendering, the rollout worker and the
# state sampler (libraries), and the actor node (wiring to DDS).
set(models
  ${CMAKE_CURRENT_SOURCE_DIR}/models/reacher.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/models/swimmer.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/models/half_cheetah.xml)
set(builtin_models ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cc)
clrvis_embed_files(OUT ${builtin_models} HEADER actors/env_spec.h FUNCTION BuiltinModelXml
                   FILES ${models})

clrvis_library(clrvis_actors
  SOURCES
    mujoco_errors.cc
    env_spec.cc
    env.cc
    renderer.cc
    rollout_worker.cc
    state_sampler.cc
    episode_strip.cc
    actor_loop.cc
    ${builtin_models}
  DEPS clrvis_core clrvis_nn clrvis_image mujoco::mujoco PkgConfig::OSMESA)

clrvis_test(actors_test SOURCES env_test.cc renderer_test.cc rollout_worker_test.cc
  state_sampler_test.cc episode_strip_test.cc actor_loop_test.cc DEPS clrvis_actors)

# the actor node: policy weights and sample requests in, rollout chunks and label frames out
clrvis_library(clrvis_actor_node
  SOURCES actor_node.cc
  DEPS clrvis_actors clrvis_dds)
