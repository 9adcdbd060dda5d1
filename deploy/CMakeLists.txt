# deploy: the `clrvis` binary (one subcommand per role or tool; each command is wiring), and the
# libraries behind the commands that launch and supervise: the run config, a run's folder and
# nodes and their supervision, an experiment's plan, job scheduling, results and report.
# what commands need at run time, compiled in (deploy/shipped_files.h)
set(shipped configs/reacher.yaml configs/swimmer.yaml configs/half_cheetah.yaml
    plot_experiment.gp plot_break_even.gp plot_run.gp plot_oracle.gp)
list(TRANSFORM shipped PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE shipped_files)
set(shipped_cc ${CMAKE_CURRENT_BINARY_DIR}/shipped_files.cc)
clrvis_embed_files(OUT ${shipped_cc} HEADER deploy/shipped_files.h FUNCTION ShippedFile
                   FILES ${shipped_files} NAMES ${shipped})

clrvis_library(clrvis_deploy
  SOURCES
    ${shipped_cc}
    run_config.cc
    run_folder.cc
    run_session.cc
    node_table.cc
    run_record.cc
    run_compare.cc
    supervisor.cc
    experiment_method.cc
    experiment_plan.cc
    job_scheduler.cc
    job_progress.cc
    experiment_results.cc
    csv_table.cc
    dashboard_data.cc
    dashboard_server.cc
    experiment_report.cc
    experiment_stats.cc
    break_even.cc
    learner_options.cc
  DEPS clrvis_core clrvis_dds clrvis_learner clrvis_embedder clrvis_labeler
       clrvis_labeler_guard clrvis_labeler_web nlohmann_json::nlohmann_json)

# DDS Security keystores (OpenSSL)
clrvis_library(clrvis_keystore
  SOURCES keystore.cc pki.cc security_documents.cc
  DEPS clrvis_core clrvis_dds OpenSSL::Crypto)

add_executable(clrvis clrvis_main.cc cmd_env.cc cmd_oracle.cc cmd_tsne.cc cmd_nodes.cc
  cmd_calibrate.cc cmd_run.cc cmd_experiment.cc cmd_capture.cc cmd_record.cc cmd_replay.cc
  cmd_behaviour.cc cmd_human_time.cc cmd_security.cc cmd_status.cc cli_options.cc)
target_compile_options(clrvis PRIVATE ${CLRVIS_WARNINGS})
# `clrvis human-time` runs the scripted person of labeler/web/tools with Node.js
target_compile_definitions(clrvis PRIVATE CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}"
  CLRVIS_NODE="${NODE_EXECUTABLE}")
target_link_libraries(clrvis PRIVATE clrvis_deploy clrvis_learner clrvis_learner_node
  clrvis_embedder_node clrvis_labeler_node clrvis_labeler_calibration clrvis_labeler_human_time
  clrvis_labeler_web clrvis_actor_node clrvis_keystore
  clrvis_capture clrvis_mcap clrvis_embedder clrvis_actors clrvis_dds clrvis_core CLI11::CLI11)

# `cmake --install` (and the .deb of CPack, top CMakeLists.txt): the binary, and for people to
# read and copy the shipped configs, the DDS profile and the gnuplot scripts (the binary has
# its own compiled-in copies and needs none of them)
include(GNUInstallDirs)
install(TARGETS clrvis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/clrvis/configs
        FILES_MATCHING PATTERN "*.yaml")
install(FILES profiles/clrvis.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/clrvis/profiles)
install(FILES plot_experiment.gp plot_break_even.gp plot_run.gp plot_oracle.gp
        DESTINATION ${CMAKE_INSTALL_DATADIR}/clrvis/plots)
install(FILES ${CLRVIS_SOURCE_ROOT}/README.md ${CLRVIS_SOURCE_ROOT}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CLRVIS_SOURCE_ROOT}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
        FILES_MATCHING PATTERN "*.md")

clrvis_test(run_config_test SOURCES run_config_test.cc DEPS clrvis_deploy)
clrvis_test(keystore_test SOURCES keystore_test.cc DEPS clrvis_keystore clrvis_deploy)
clrvis_test(experiment_report_test SOURCES experiment_report_test.cc experiment_stats_test.cc
  break_even_test.cc
  DEPS clrvis_deploy)
clrvis_test(launch_test SOURCES run_folder_test.cc supervisor_test.cc run_compare_test.cc
  node_table_test.cc dashboard_data_test.cc
  DEPS clrvis_deploy clrvis_keystore)
clrvis_test(experiment_plan_test SOURCES experiment_plan_test.cc job_scheduler_test.cc
  job_progress_test.cc
  experiment_results_test.cc DEPS clrvis_deploy)
