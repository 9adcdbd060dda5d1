# core: what every node shares. Pure-logic libraries never link Fast DDS, MuJoCo or OpenCV:
#   clrvis_core   status values, config loading, files, the thread pool, the plain values that
#                 travel between roles (feedback, rollout chunks, sample requests and frames,
#                 node reports), the human ranking log, the tasks' specs
#   clrvis_nn     Eigen layers, optimisers, running statistics, the policy and the reward net
#                 as they travel between roles
#   clrvis_image  RGB images and their PNG encoding (OpenCV)
#   clrvis_mcap   MCAP files (topic captures)
#   clrvis_dds    the only code that includes Fast DDS: participant, topics, QoS, the WaitSet
#                 loop, conversions to and from the wire types
#   clrvis_capture  recording the topics to MCAP and replaying them (DDS + MCAP)
clrvis_library(clrvis_core
  SOURCES
    status.cc
    task_spec.cc
    yaml_tree.cc
    yaml_fields.cc
    config.cc
    binary_io.cc
    feedback.cc
    rollout_chunk.cc
    node_report.cc
    ranking_log.cc
    durable_lines.cc
    state_observations.cc
    comparison_log.cc
    child_process.cc
    crash_report.cc
    crc32.cc
    files.cc
    folder_lock.cc
    host_name.cc
    shm_cleanup.cc
    build_info.cc
    thread_pool.cc
    actor_identities.cc
  DEPS yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
# what a run's bytes depend on (core/build_info.h): the commit, at every build
# (core/build_commit.cmake), and the flags of this configuration
set(clrvis_commit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.h)
add_custom_target(clrvis_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CLRVIS_SOURCE_ROOT} -DOUT=${clrvis_commit_header}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/build_commit.cmake
  BYPRODUCTS ${clrvis_commit_header}
  VERBATIM)
add_dependencies(clrvis_core clrvis_build_commit)
target_include_directories(clrvis_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(CLRVIS_FLAGS "${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}")
if(CLRVIS_NATIVE)
  string(APPEND CLRVIS_FLAGS " -march=native")
endif()
if(CLRVIS_SANITIZE)
  string(APPEND CLRVIS_FLAGS " -fsanitize=address,undefined")
endif()
string(REGEX REPLACE "  +" " " CLRVIS_FLAGS "${CLRVIS_FLAGS}")
set_source_files_properties(build_info.cc PROPERTIES COMPILE_DEFINITIONS
  "CLRVIS_BUILD_FLAGS=\"${CLRVIS_FLAGS}\";CLRVIS_VERSION=\"${PROJECT_VERSION}\"")

clrvis_library(clrvis_nn
  SOURCES
    nn/mlp.cc
    nn/optim.cc
    nn/running_stats.cc
    nn/policy_snapshot.cc
    nn/reward_net.cc
  DEPS clrvis_core Eigen3::Eigen)

clrvis_library(clrvis_image
  SOURCES image.cc
  DEPS clrvis_core ${OpenCV_LIBS})
target_include_directories(clrvis_image PRIVATE ${OpenCV_INCLUDE_DIRS})

set(builtin_profile ${CMAKE_CURRENT_BINARY_DIR}/builtin_profile.cc)
clrvis_embed_files(OUT ${builtin_profile} HEADER core/dds/builtin_profile.h
                   FUNCTION BuiltinDdsProfile FILES ${CLRVIS_SOURCE_ROOT}/deploy/profiles/clrvis.xml)
clrvis_library(clrvis_dds
  SOURCES
    ${builtin_profile}
    dds/participant.cc
    dds/participant_options.cc
    dds/peer_directory.cc
    dds/discovery_qos.cc
    dds/rtps_ports.cc
    dds/roles.cc
    dds/map_msg.cc
    dds/security.cc
    dds/identity_roster.cc
    dds/run_identity.cc
    dds/topics.cc
    dds/take_loop.cc
    dds/feedback_msg.cc
    dds/weights_msg.cc
    dds/rollout_msg.cc
    dds/sampling_msg.cc
    dds/node_status_msg.cc
    dds/status_beacon.cc
    dds/role_endpoints.cc
    dds/peer_watch.cc
  DEPS clrvis_core clrvis_nn clrvis_idl fastrtps fastcdr OpenSSL::Crypto)

clrvis_test(core_test SOURCES status_test.cc yaml_tree_test.cc shm_cleanup_test.cc ranking_log_test.cc comparison_log_test.cc node_report_test.cc
  rollout_chunk_test.cc child_process_test.cc thread_pool_test.cc crash_report_test.cc
  actor_identities_test.cc frame_gate_test.cc DEPS clrvis_core)
clrvis_test(nn_test SOURCES nn/nn_test.cc nn/reward_net_test.cc DEPS clrvis_nn)
# the wire types, run ids, peer watch, RTPS ports and participant options (no participant needed)
clrvis_test(dds_msg_test SOURCES dds/msg_test.cc dds/run_identity_test.cc dds/peer_watch_test.cc dds/rtps_ports_test.cc
  dds/participant_options_test.cc
  DEPS clrvis_dds)

# MCAP files (topic captures), zstd- or lz4-compressed chunks (Debian libzstd-dev, liblz4-dev)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
clrvis_library(clrvis_mcap
  SOURCES mcap/writer.cc mcap/reader.cc mcap/compression.cc
  DEPS clrvis_core PkgConfig::ZSTD PkgConfig::LZ4)
clrvis_test(mcap_test SOURCES mcap/mcap_test.cc DEPS clrvis_mcap)

# topic captures over DDS: recording every topic to MCAP and replaying it
clrvis_library(clrvis_capture
  SOURCES
    dds/capture_topics.cc
    dds/recorder.cc
    dds/replayer.cc
    dds/captured_rounds.cc
  DEPS clrvis_dds clrvis_mcap)

# the run's web pages' HTTP server (the labeling page, the dashboard): who may use it (token,
# cookie, Host, CSRF header, security headers) and the slow-client deadlines (cpp-httplib)
clrvis_library(clrvis_http_guard SOURCES http/page_guard.cc DEPS clrvis_core)
clrvis_test(page_guard_test SOURCES http/page_guard_test.cc DEPS clrvis_http_guard)
clrvis_library(clrvis_http
  SOURCES http/deadline_http.cc http/guarded_server.cc
  DEPS clrvis_core clrvis_http_guard PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
clrvis_test(guarded_server_test SOURCES http/guarded_server_test.cc DEPS clrvis_http)
