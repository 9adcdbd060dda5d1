# actors: the paper's three MuJoCo environments, their oracle rewards, and offscreen rendering.
set(models
  ${CMAKE_CURRENT_SOURCE_DIR}/models/reacher.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/models/swimmer.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/models/half_cheetah.xml)
set(builtin_models ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cc)
add_custom_command(
  OUTPUT ${builtin_models}
  COMMAND ${CMAKE_COMMAND} "-DMODELS=${models}" -DOUT=${builtin_models}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  DEPENDS ${models} ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  COMMENT "embedding MJCF models"
  VERBATIM)

clrvis_library(clrvis_actors
  SOURCES
    mujoco_errors.cc
    env_spec.cc
    env.cc
    image.cc
    renderer.cc
    ${builtin_models}
  DEPS clrvis_core mujoco::mujoco PkgConfig::OSMESA ${OpenCV_LIBS})
target_include_directories(clrvis_actors PRIVATE ${OpenCV_INCLUDE_DIRS})

clrvis_test(actors_test SOURCES env_test.cc renderer_test.cc DEPS clrvis_actors)

# the actor node: environments, policy weights in, rollout chunks and label frames out
clrvis_library(clrvis_actor_node
  SOURCES actor_node.cc
  DEPS clrvis_actors clrvis_learner clrvis_dds)
