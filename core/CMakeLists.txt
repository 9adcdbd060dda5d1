# core: what every node shares: status values, config loading, DDS helpers.
clrvis_library(clrvis_core
  SOURCES
    status.cc
    yaml_fields.cc
    config.cc
    binary_io.cc
    feedback.cc
    crc32.cc
    files.cc
  DEPS yaml-cpp)

# DDS helpers live in their own target so pure-logic code never links Fast DDS.
clrvis_library(clrvis_dds
  SOURCES
    dds/participant.cc
    dds/topics.cc
    dds/take_loop.cc
    dds/feedback_msg.cc
  DEPS clrvis_core clrvis_idl fastrtps fastcdr)
target_compile_definitions(clrvis_dds PRIVATE CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}")

# nn: Eigen layers, policy head, optimisers (no deep-learning framework)
clrvis_library(clrvis_nn
  SOURCES
    nn/mlp.cc
    nn/optim.cc
  DEPS clrvis_core Eigen3::Eigen)

clrvis_test(core_test SOURCES status_test.cc DEPS clrvis_core)
clrvis_test(nn_test SOURCES nn/nn_test.cc DEPS clrvis_nn)

# MCAP files (topic captures), zstd-compressed chunks (Debian libzstd-dev)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
clrvis_library(clrvis_mcap
  SOURCES mcap/mcap.cc
  DEPS clrvis_core PkgConfig::ZSTD)
clrvis_test(mcap_test SOURCES mcap/mcap_test.cc DEPS clrvis_mcap)
