# A run as `clrvis run` makes it: the run config, its folder and session, its repeat record and
# the comparison of two runs, the node supervisor, the table of its nodes, the learner's options
# and the CSV logs' reader
clrvis_library(clrvis_run
  SOURCES
    run_config.cc
    run_folder.cc
    run_session.cc
    node_table.cc
    run_record.cc
    run_compare.cc
    supervisor.cc
    learner_options.cc
    csv_table.cc
    page_announcer.cc
  DEPS clrvis_core clrvis_dds clrvis_learner clrvis_embedder clrvis_labeler clrvis_security
       clrvis_shipped clrvis_http_guard nlohmann_json::nlohmann_json)
clrvis_test(run_config_test SOURCES run_config_test.cc csv_table_test.cc DEPS clrvis_run)
clrvis_test(launch_test SOURCES run_folder_test.cc supervisor_test.cc run_compare_test.cc
  node_table_test.cc page_announcer_test.cc DEPS clrvis_run)
