# Multi-process and integration tests. Unit tests live beside their sources.
add_library(clrvis_test_support STATIC support/processes.cc support/samples.cc
  support/status_watch.cc support/hostile.cc support/netns.cc support/reference_run.cc)
target_include_directories(clrvis_test_support PUBLIC ${CLRVIS_SOURCE_ROOT})
target_compile_definitions(clrvis_test_support PRIVATE CLRVIS_BINARY_DIR="${CMAKE_BINARY_DIR}"
  CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}")
target_link_libraries(clrvis_test_support PUBLIC clrvis_core clrvis_dds clrvis_idl clrvis_image GTest::gtest
  nlohmann_json::nlohmann_json)

add_executable(dds_peer dds_peer.cc)
target_compile_options(dds_peer PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(dds_peer PRIVATE clrvis_dds)

clrvis_test(dds_roundtrip_test SOURCES dds_roundtrip_test.cc
  DEPS clrvis_dds clrvis_test_support LABELS integration)
add_dependencies(dds_roundtrip_test dds_peer)
# a node's endpoints as the roles table gives its role (one participant, no peer)
clrvis_test(role_endpoints_test SOURCES role_endpoints_test.cc
  DEPS clrvis_dds clrvis_test_support LABELS integration)
clrvis_test(dds_shm_test SOURCES dds_shm_test.cc
  DEPS clrvis_dds clrvis_test_support LABELS integration SERIAL)
add_dependencies(dds_shm_test dds_peer)

# DDS Security between participants of one process: keystores, authentication, permissions
clrvis_test(secure_dds_test SOURCES secure_dds_test.cc
  DEPS clrvis_dds clrvis_security clrvis_test_support LABELS integration)
clrvis_test(forged_permissions_test SOURCES forged_permissions_test.cc
  DEPS clrvis_dds clrvis_security clrvis_test_support LABELS integration)
clrvis_test(frame_deal_test SOURCES frame_deal_test.cc
  DEPS clrvis_dds clrvis_security clrvis_test_support LABELS integration)

clrvis_test(oracle_learning_test SOURCES oracle_learning_test.cc
  DEPS clrvis_deploy clrvis_learner clrvis_actors LABELS slow)

# interposes malloc, which the sanitizers own
if(NOT CLRVIS_SANITIZE)
  clrvis_test(no_alloc_test SOURCES no_alloc_test.cc DEPS clrvis_actors clrvis_learner)
endif()

# the libraries of two roles together, without DDS: PPO on MuJoCo's environments and on the
# actors' rollout chunks, the policy as actors receive it, the contrastive encoder on rendered
# frames, reward learning from the labelers' feedback
clrvis_test(ppo_env_test SOURCES ppo_trainer_test.cc ppo_learner_test.cc policy_snapshot_test.cc
  DEPS clrvis_actors clrvis_learner clrvis_dds)
clrvis_test(encoder_test SOURCES encoder_test.cc DEPS clrvis_actors clrvis_embedder)
clrvis_test(reward_recovery_test SOURCES reward_recovery_test.cc
  DEPS clrvis_learner clrvis_labeler)

add_executable(dataset_writer dataset_writer.cc)
target_compile_options(dataset_writer PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(dataset_writer PRIVATE clrvis_learner)
clrvis_test(dataset_crash_test SOURCES dataset_crash_test.cc
  DEPS clrvis_learner clrvis_test_support LABELS integration)
add_dependencies(dataset_crash_test dataset_writer)

clrvis_test(embedder_node_test SOURCES embedder_node_test.cc
  DEPS clrvis_dds clrvis_actors clrvis_learner clrvis_test_support LABELS integration)
add_dependencies(embedder_node_test clrvis)

clrvis_test(labeler_node_test SOURCES labeler_node_test.cc
  DEPS clrvis_dds clrvis_test_support PkgConfig::HTTPLIB LABELS integration)
add_dependencies(labeler_node_test clrvis)

clrvis_test(cli_test SOURCES cli_test.cc DEPS clrvis_mcap clrvis_test_support LABELS integration)
add_dependencies(cli_test clrvis)
clrvis_test(hostile_inputs_test SOURCES hostile_inputs_test.cc
  DEPS clrvis_mcap clrvis_image clrvis_test_support LABELS integration)
add_dependencies(hostile_inputs_test clrvis)

# the labeling page in Debian's Chromium (playwright-core from labeler/web/node_modules)
clrvis_test(labeler_page_test SOURCES labeler_page_test.cc
  DEPS clrvis_dds clrvis_actors clrvis_test_support LABELS integration browser)
target_compile_definitions(labeler_page_test PRIVATE CLRVIS_NODE="${NODE_EXECUTABLE}")
add_dependencies(labeler_page_test clrvis)

# the comparison page (DRLHP with a person) in Debian's Chromium against its real server
# (labeler/web/test/compare_driver.mjs)
clrvis_test(compare_page_test SOURCES compare_page_test.cc
  DEPS clrvis_dds clrvis_actors clrvis_labeler_web clrvis_test_support LABELS integration browser)
target_compile_definitions(compare_page_test PRIVATE CLRVIS_NODE="${NODE_EXECUTABLE}")
add_dependencies(compare_page_test clrvis)

# the run's dashboard in Debian's Chromium, on a live run (deploy/dashboard/page/test/dashboard_driver.mjs)
clrvis_test(dashboard_page_test SOURCES dashboard_page_test.cc
  DEPS clrvis_core clrvis_test_support PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  LABELS integration browser system)
target_compile_definitions(dashboard_page_test PRIVATE CLRVIS_NODE="${NODE_EXECUTABLE}")
add_dependencies(dashboard_page_test clrvis)

# the human-time model's scripted person in the page (Chromium), through `clrvis human-time`
clrvis_test(human_time_page_test SOURCES human_time_page_test.cc
  DEPS clrvis_labeler_human_time clrvis_test_support LABELS integration browser)
add_dependencies(human_time_page_test clrvis)

# whole runs through `clrvis run` (each uses both cores; one at a time)
clrvis_test(system_test SOURCES system_test.cc DEPS clrvis_dds clrvis_test_support
  LABELS integration system SERIAL)
add_dependencies(system_test clrvis)
# a person's ranking the killed learner never got, taken from the labeler's log on resume
clrvis_test(human_resume_test SOURCES human_resume_test.cc
  DEPS clrvis_learner clrvis_test_support PkgConfig::HTTPLIB LABELS integration system SERIAL)
add_dependencies(human_resume_test clrvis)
# a full disk under comparisons.log: the learner stops with the reason, a resume loses nothing
clrvis_test(disk_full_test SOURCES disk_full_test.cc
  DEPS clrvis_learner clrvis_test_support LABELS integration system SERIAL)
add_dependencies(disk_full_test clrvis)
# `cmake --install`, the .deb, and the packaged binary with the source tree hidden
clrvis_test(install_test SOURCES install_test.cc DEPS clrvis_test_support
  LABELS integration system)
add_dependencies(install_test clrvis)
# slow: a second build out of tree, and `clrvis experiment` with its figures from there
add_test(NAME out_of_tree_build_test
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_build.sh ${CLRVIS_SOURCE_ROOT})
set_tests_properties(out_of_tree_build_test PROPERTIES LABELS "slow" TIMEOUT 1800)
# every relative link of README.md, CHANGELOG.md, docs/, results/ and bench/ resolves inside
# the repository
add_test(NAME doc_links_test COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doc_links.sh
  ${CLRVIS_SOURCE_ROOT})
set_tests_properties(doc_links_test PROPERTIES LABELS "unit")
# deploy/reproduce.sh's reuse of another mode's finished jobs (deploy/reuse_jobs.sh)
add_test(NAME reuse_jobs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reuse_jobs_test.sh
  ${CLRVIS_SOURCE_ROOT})
set_tests_properties(reuse_jobs_test PROPERTIES LABELS "unit")
# results/README.md's generated tables are what the committed results' CSVs make, and its prose
# and README.md's quote them as they are
add_test(NAME results_tables_test
  COMMAND $<TARGET_FILE:clrvis> tables --readme ${CLRVIS_SOURCE_ROOT}/results/README.md --check
  --quotes-in ${CLRVIS_SOURCE_ROOT}/README.md)
set_tests_properties(results_tables_test PROPERTIES LABELS "unit")
add_test(NAME drlhp_study_tables_test
  COMMAND $<TARGET_FILE:clrvis> tables --readme ${CLRVIS_SOURCE_ROOT}/results/drlhp-study/README.md
  --check)
set_tests_properties(drlhp_study_tables_test PROPERTIES LABELS "unit")
# every C++ source as clang-format (.clang-format) writes it
add_test(NAME format_test COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh
  ${CLRVIS_SOURCE_ROOT})
set_tests_properties(format_test PROPERTIES LABELS "unit")
# `clrvis status` on a live run: every node with its host, health and counters
clrvis_test(status_command_test SOURCES status_command_test.cc DEPS clrvis_test_support
  nlohmann_json::nlohmann_json LABELS integration system)
add_dependencies(status_command_test clrvis)
# whole runs with DDS Security: strangers and another CA's nodes cannot touch them; recorded
# and replayed with the keystore
clrvis_test(secure_run_test SOURCES secure_run_test.cc DEPS clrvis_test_support clrvis_deploy
  clrvis_mcap LABELS integration system)
add_dependencies(secure_run_test clrvis)
# without security: a run's nodes take samples from the run's writers of each topic only
clrvis_test(run_writers_test SOURCES run_writers_test.cc DEPS clrvis_test_support clrvis_deploy
  LABELS integration system)
add_dependencies(run_writers_test clrvis)
# runs that repeat bit for bit: beside other tests (not SERIAL), where timing differs most
clrvis_test(repeat_test SOURCES repeat_test.cc DEPS clrvis_test_support clrvis_deploy
  LABELS integration system)
add_dependencies(repeat_test clrvis)

# the cluster as it really is: a secure run across three namespaces under each fault, the
# undisturbed run's bytes after each (root; minutes each: label chaos, run by bench/chaos_bench)
clrvis_test(chaos_test SOURCES chaos_test.cc DEPS clrvis_test_support clrvis_deploy
  nlohmann_json::nlohmann_json LABELS chaos slow netns)
add_dependencies(chaos_test clrvis)
# scale: 1-16 actors on one host, and 4-16 spread over four namespaces (by peers, by a discovery
# server) with the one-host run's bytes (minutes each: label scale, run by bench/scale_bench)
clrvis_test(scale_test SOURCES scale_test.cc DEPS clrvis_test_support clrvis_deploy
  LABELS scale slow netns)
add_dependencies(scale_test clrvis)
# discovery that recovers: lone nodes make themselves again, the embedder gives up for its
# supervisor, a node waiting for its peers says so
clrvis_test(discovery_test SOURCES discovery_test.cc DEPS clrvis_test_support
  LABELS integration)
add_dependencies(discovery_test clrvis)
clrvis_test(actor_node_test SOURCES actor_node_test.cc
  DEPS clrvis_dds clrvis_actors clrvis_learner clrvis_test_support LABELS integration)
add_dependencies(actor_node_test clrvis)

# actors on another "host": two network namespaces over a veth pair (root)
clrvis_test(netns_test SOURCES netns_test.cc DEPS clrvis_test_support clrvis_deploy
  LABELS integration system netns SERIAL)
add_dependencies(netns_test clrvis)

# captures read by another MCAP implementation (npm @mcap/core, tests/mcap_js)
clrvis_test(mcap_js_test SOURCES mcap_js_test.cc
  DEPS clrvis_mcap clrvis_test_support nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(mcap_js_test PRIVATE CLRVIS_NODE="${NODE_EXECUTABLE}")

clrvis_test(record_test SOURCES record_test.cc
  DEPS clrvis_dds clrvis_mcap clrvis_test_support nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(record_test PRIVATE CLRVIS_NODE="${NODE_EXECUTABLE}")
add_dependencies(record_test clrvis)

# the rounds of a committed capture, as the tools that study recorded rounds read them
clrvis_test(captured_rounds_test SOURCES captured_rounds_test.cc DEPS clrvis_capture)
# a run's own recorder (--run-id, learner.frame_readers 4) captures every frame of every round
clrvis_test(recorded_rounds_test SOURCES recorded_rounds_test.cc
  DEPS clrvis_capture clrvis_test_support LABELS integration system)
add_dependencies(recorded_rounds_test clrvis)

# nodes fed the committed captures (tests/data/captures) by `clrvis replay`
clrvis_test(capture_replay_test SOURCES capture_replay_test.cc capture_run_replay_test.cc
  DEPS clrvis_dds clrvis_mcap clrvis_test_support LABELS integration)
add_dependencies(capture_replay_test clrvis)

# the MCAP reader under libFuzzer (Debian clang)
add_subdirectory(fuzz)

# `clrvis experiment` on a tiny config: interrupted, resumed, results and figures
clrvis_test(experiment_test SOURCES experiment_test.cc DEPS clrvis_test_support
  LABELS integration system SERIAL)
add_dependencies(experiment_test clrvis)
# an experiment's plan run by GNU parallel and by a one-node Slurm (its daemons started by the
# test), collected to the one-machine bytes
clrvis_test(cluster_experiment_test SOURCES cluster_experiment_test.cc
  DEPS clrvis_core clrvis_test_support LABELS integration system slow cluster SERIAL)
add_dependencies(cluster_experiment_test clrvis)
