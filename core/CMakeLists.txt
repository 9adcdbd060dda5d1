# core: what every node shares: status values, config loading, DDS helpers.
clrvis_library(clrvis_core
  SOURCES
    status.cc
    yaml_fields.cc
    config.cc
  DEPS yaml-cpp)

# DDS helpers live in their own target so pure-logic code never links Fast DDS.
clrvis_library(clrvis_dds
  SOURCES
    dds/participant.cc
    dds/topics.cc
    dds/take_loop.cc
  DEPS clrvis_core clrvis_idl fastrtps fastcdr)
target_compile_definitions(clrvis_dds PRIVATE CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}")

clrvis_test(core_test SOURCES status_test.cc config_test.cc DEPS clrvis_core)
