# the live dashboard of `clrvis run`: what it shows (from the run's CSV logs and its nodes'
# statuses), its server (core/http's guarded server) and its page (page/: npm packages
# installed by deploy/install-deps.sh, bundled with esbuild and compiled into the binary as
# dashboard_assets.cc)
clrvis_web_page(${CMAKE_CURRENT_SOURCE_DIR}/page ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  "the dashboard's page")
clrvis_library(clrvis_dashboard
  SOURCES dashboard_data.cc dashboard_server.cc ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  DEPS clrvis_run clrvis_http nlohmann_json::nlohmann_json)
clrvis_test(dashboard_data_test SOURCES dashboard_data_test.cc DEPS clrvis_dashboard)
