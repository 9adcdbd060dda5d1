# deploy: the `clrvis` binary (one subcommand per role or tool), configs and DDS profiles.
clrvis_library(clrvis_deploy
  SOURCES
    run_config.cc
    experiment_report.cc
  DEPS clrvis_core clrvis_learner clrvis_learner_node clrvis_embedder clrvis_labeler)
target_compile_definitions(clrvis_deploy PRIVATE CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}")

add_executable(clrvis clrvis_main.cc cmd_env.cc cmd_oracle.cc cmd_tsne.cc cmd_nodes.cc
  cmd_calibrate.cc cmd_run.cc cmd_experiment.cc cmd_capture.cc cmd_record.cc cmd_replay.cc capture_topics.cc
  supervisor.cc)
target_compile_options(clrvis PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(clrvis PRIVATE nlohmann_json::nlohmann_json clrvis_deploy clrvis_learner clrvis_embedder_node
  clrvis_mcap clrvis_labeler_node clrvis_labeler_calibration clrvis_learner_node clrvis_actor_node
  clrvis_embedder clrvis_actors clrvis_dds clrvis_core CLI11::CLI11)

clrvis_test(run_config_test SOURCES run_config_test.cc DEPS clrvis_deploy)
clrvis_test(experiment_report_test SOURCES experiment_report_test.cc DEPS clrvis_deploy)
