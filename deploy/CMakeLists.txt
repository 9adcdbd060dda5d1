# deploy: the `clrvis` binary (cli/: one subcommand per role or tool, each wiring), and the
# libraries behind its commands, a folder each: security/, run/, experiment/, dashboard/; the
# shipped configs, DDS profiles, gnuplot scripts and the front-door scripts.
# what commands need at run time, compiled in (deploy/shipped_files.h)
set(shipped configs/reacher.yaml configs/swimmer.yaml configs/half_cheetah.yaml
    plot_experiment.gp plot_break_even.gp plot_run.gp plot_oracle.gp)
list(TRANSFORM shipped PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE shipped_files)
set(shipped_cc ${CMAKE_CURRENT_BINARY_DIR}/shipped_files.cc)
clrvis_embed_files(OUT ${shipped_cc} HEADER deploy/shipped_files.h FUNCTION ShippedFile
                   FILES ${shipped_files} NAMES ${shipped})

clrvis_library(clrvis_shipped SOURCES ${shipped_cc} DEPS clrvis_core)

add_subdirectory(security)    # DDS Security keystores: CAs, identities, permissions (OpenSSL)
add_subdirectory(run)         # a run: config, folder, session, record, supervisor, node table
add_subdirectory(experiment)  # `clrvis experiment`: plan, methods, jobs, results, statistics
add_subdirectory(dashboard)   # the live dashboard of `clrvis run`: its data and server

# everything deploy/ holds as libraries, for the tests and benches that drive it
add_library(clrvis_deploy INTERFACE)
target_link_libraries(clrvis_deploy INTERFACE clrvis_run clrvis_experiment clrvis_dashboard
  clrvis_security)

# the binary: cli/ holds its main and one file per command (wiring only)
add_executable(clrvis cli/clrvis_main.cc cli/cmd_env.cc cli/cmd_oracle.cc cli/cmd_tsne.cc
  cli/cmd_nodes.cc cli/cmd_calibrate.cc cli/cmd_run.cc cli/cmd_experiment.cc
  cli/experiment_outputs.cc cli/cmd_capture.cc cli/cmd_record.cc cli/cmd_replay.cc cli/cmd_behaviour.cc cli/cmd_human_time.cc cli/human_time_rounds.cc cli/human_time_compare.cc
  cli/cmd_security.cc cli/cmd_status.cc cli/cmd_tables.cc cli/cli_options.cc)
target_compile_options(clrvis PRIVATE ${CLRVIS_WARNINGS})
# `clrvis human-time` runs the scripted person of labeler/web/tools with Node.js
target_compile_definitions(clrvis PRIVATE CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}"
  CLRVIS_NODE="${NODE_EXECUTABLE}")
target_link_libraries(clrvis PRIVATE clrvis_run clrvis_experiment clrvis_dashboard
  clrvis_security clrvis_learner clrvis_learner_node
  clrvis_embedder_node clrvis_labeler_node clrvis_labeler_calibration clrvis_labeler_human_time
  clrvis_labeler_web clrvis_actor_node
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
