# labeler: the simulated CLRVis human, the DRLHP oracle baseline and the labeling page's server,
# as libraries testable without DDS; the labeler node wires them to DDS.
clrvis_library(clrvis_labeler
  SOURCES
    drlhp.cc
    ward.cc
    simulated_human.cc
    ranking_agreement.cc
    labeler_config.cc
  DEPS clrvis_core Eigen3::Eigen)

clrvis_test(labeler_test SOURCES drlhp_test.cc ward_test.cc ranking_agreement_test.cc
  DEPS clrvis_labeler)


# the labeling page (labeler/web: npm packages installed by deploy/install-deps.sh), bundled
# with esbuild and compiled into the binary as web_assets.cc
set(web_dir ${CMAKE_CURRENT_SOURCE_DIR}/web)
clrvis_web_page(${web_dir} ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc "the labeling page")
add_test(NAME labeler_web_model_test COMMAND ${NODE_EXECUTABLE} --test ${web_dir}/test/clusters.test.mjs)

# the human labeler's HTTP server (core/http's guarded server) with the page
clrvis_library(clrvis_labeler_web
  SOURCES human_server.cc compare_server.cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
  DEPS clrvis_core clrvis_http PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
clrvis_test(human_server_test SOURCES human_server_test.cc compare_server_test.cc
  DEPS clrvis_labeler_web)

# `clrvis calibrate`: seconds per ranking from the human labeler's logs
clrvis_library(clrvis_labeler_calibration
  SOURCES calibration.cc
  DEPS clrvis_core nlohmann_json::nlohmann_json)
clrvis_test(calibration_test SOURCES calibration_test.cc DEPS clrvis_labeler_calibration)

# the human-time model: what a scripted person in the page does, and its KLM seconds
clrvis_library(clrvis_labeler_human_time
  SOURCES human_time_plan.cc human_time_model.cc
  DEPS clrvis_labeler nlohmann_json::nlohmann_json)
clrvis_test(human_time_test SOURCES human_time_test.cc DEPS clrvis_labeler_human_time)
add_test(NAME labeler_lasso_plan_test COMMAND ${NODE_EXECUTABLE} --test ${web_dir}/test/lasso_plan.test.mjs)

# the labeler's logic: frames and maps in, feedback out, on an injected clock (no DDS)
clrvis_library(clrvis_labeler_loop
  SOURCES labeler_loop.cc person_comparisons.cc
  DEPS clrvis_labeler clrvis_labeler_web clrvis_nn)
clrvis_test(labeler_loop_test SOURCES labeler_loop_test.cc person_comparisons_test.cc
  DEPS clrvis_labeler_loop)

# the node: the loop wired to DDS and the page
clrvis_library(clrvis_labeler_node
  SOURCES labeler_node.cc
  DEPS clrvis_labeler_loop clrvis_labeler_web clrvis_dds)
