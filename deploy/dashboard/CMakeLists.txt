# the live dashboard of `clrvis run`: what it shows (from the run's CSV logs and its nodes'
# statuses), its server (core/http's guarded server) and its page (page/: npm packages
# installed by deploy/install-deps.sh, bundled with esbuild and compiled into the binary as
# dashboard_assets.cc)
set(page_dir ${CMAKE_CURRENT_SOURCE_DIR}/page)
if(NOT NODE_EXECUTABLE OR NOT EXISTS ${page_dir}/node_modules/esbuild/package.json)
  message(FATAL_ERROR "the dashboard needs Node.js and deploy/dashboard/page/node_modules: "
                      "run deploy/install-deps.sh (it runs `npm ci` there)")
endif()
file(GLOB_RECURSE page_sources CONFIGURE_DEPENDS ${page_dir}/src/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  COMMAND ${NODE_EXECUTABLE} ${page_dir}/build.mjs --out-dir ${CMAKE_CURRENT_BINARY_DIR}/page
          --cc ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  DEPENDS ${page_sources} ${page_dir}/build.mjs ${page_dir}/package-lock.json
          ${CLRVIS_SOURCE_ROOT}/core/http/embed_assets.mjs
  COMMENT "building the dashboard's page (esbuild)")
clrvis_library(clrvis_dashboard
  SOURCES dashboard_data.cc dashboard_server.cc ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  DEPS clrvis_run clrvis_http nlohmann_json::nlohmann_json)
clrvis_test(dashboard_data_test SOURCES dashboard_data_test.cc DEPS clrvis_dashboard)
