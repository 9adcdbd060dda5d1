# the live dashboard of `clrvis run`: what it shows (from the run's CSV logs and its nodes'
# statuses) and its server (core/http's guarded server; its page is bundled with the labeling
# page's, labeler/web/src/dashboard)
clrvis_library(clrvis_dashboard
  SOURCES dashboard_data.cc dashboard_server.cc
  DEPS clrvis_run clrvis_http clrvis_labeler_web nlohmann_json::nlohmann_json)
clrvis_test(dashboard_data_test SOURCES dashboard_data_test.cc DEPS clrvis_dashboard)
