# labeler: the simulated CLRVis human, the DRLHP oracle baseline and (later) the web page, as
# libraries testable without DDS.
clrvis_library(clrvis_labeler
  SOURCES
    drlhp.cc
    ward.cc
    simulated_human.cc
    labeler_config.cc
  DEPS clrvis_core Eigen3::Eigen)

clrvis_test(labeler_test SOURCES drlhp_test.cc ward_test.cc DEPS clrvis_labeler)


# the human labeler's HTTP server (cpp-httplib, nlohmann-json)
clrvis_library(clrvis_labeler_web
  SOURCES human_server.cc
  DEPS clrvis_core PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
clrvis_test(human_server_test SOURCES human_server_test.cc DEPS clrvis_labeler_web)

# the node: DDS adapters around the labelers
clrvis_library(clrvis_labeler_node
  SOURCES labeler_node.cc
  DEPS clrvis_labeler clrvis_labeler_web clrvis_dds)
