cmake_minimum_required(VERSION 3.22)
project(clrvis VERSION 0.1.0 LANGUAGES C CXX)

# CLRVis over DDS: reward learning from rankings of clusters of states on a t-SNE map, as a
# distributed actor/learner system over Fast DDS. See README.md and docs/design.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CLRVIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLRVIS_BUILD_TESTS "Build the gtest suite" ON)
option(CLRVIS_BUILD_BENCH "Build the Google Benchmark programs" ON)
# the project is always built on the machine that runs it (deploy/build.sh)
option(CLRVIS_NATIVE "Optimise for this machine's CPU (-march=native)" ON)

find_package(mujoco 2.2 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# DDS Security keystores and identities (Debian libssl-dev, which Fast DDS itself links)
find_package(OpenSSL REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# warnings for the project's own targets (generated IDL code is compiled without -Werror)
set(CLRVIS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual
    # gcc 12 false positives inside Eigen's AVX-512 kernels
    -Wno-maybe-uninitialized)
if(CLRVIS_NATIVE)
  add_compile_options(-march=native)
endif()
if(CLRVIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# the project's own sources may include "core/...", "actors/...": the tree root is the include root
set(CLRVIS_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

if(CLRVIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CLRVIS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# clrvis_web_page(DIR CC WHAT): the web page of the npm project DIR (its node_modules installed
# by deploy/install-deps.sh) bundled by DIR/build.mjs with esbuild into the build tree and
# compiled into the binary as the source CC (core/http/embed_assets.mjs); WHAT names it in
# messages.
find_program(NODE_EXECUTABLE node)
function(clrvis_web_page dir cc what)
  file(RELATIVE_PATH relative ${CLRVIS_SOURCE_ROOT} ${dir})
  if(NOT NODE_EXECUTABLE OR NOT EXISTS ${dir}/node_modules/esbuild/package.json)
    message(FATAL_ERROR "${what} needs Node.js and ${relative}/node_modules: "
                        "run deploy/install-deps.sh (it runs `npm ci` in ${relative})")
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/src/*)
  get_filename_component(name ${cc} NAME_WE)
  add_custom_command(
    OUTPUT ${cc}
    COMMAND ${NODE_EXECUTABLE} ${dir}/build.mjs --out-dir ${CMAKE_CURRENT_BINARY_DIR}/${name}
            --cc ${cc}
    DEPENDS ${sources} ${dir}/build.mjs ${dir}/package-lock.json
            ${CLRVIS_SOURCE_ROOT}/core/http/embed_assets.mjs
    COMMENT "building ${what} (esbuild)")
endfunction()

# clrvis_library(NAME SOURCES... DEPS ...): one library per folder, warnings on.
function(clrvis_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CLRVIS_SOURCE_ROOT})
  target_compile_options(${name} PRIVATE ${CLRVIS_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# clrvis_embed_files(OUT FILE.cc HEADER H FUNCTION F FILES... [NAMES...]): generates FILE.cc
# defining `const char* clrvis::F(const std::string& name)` over the files' texts
# (core/embed_files.cmake).
function(clrvis_embed_files)
  cmake_parse_arguments(ARG "" "OUT;HEADER;FUNCTION" "FILES;NAMES" ${ARGN})
  get_filename_component(out_name ${ARG_OUT} NAME)
  add_custom_command(
    OUTPUT ${ARG_OUT}
    COMMAND ${CMAKE_COMMAND} "-DFILES=${ARG_FILES}" "-DNAMES=${ARG_NAMES}" -DOUT=${ARG_OUT}
            -DHEADER=${ARG_HEADER} -DFUNCTION=${ARG_FUNCTION}
            -P ${CLRVIS_SOURCE_ROOT}/core/embed_files.cmake
    DEPENDS ${ARG_FILES} ${CLRVIS_SOURCE_ROOT}/core/embed_files.cmake
    COMMENT "compiling in ${out_name}"
    VERBATIM)
endfunction()

# clrvis_test(NAME SOURCES... DEPS ... [LABELS ...] [SERIAL]): a gtest program registered with
# ctest; SERIAL tests never run beside another test (they watch machine-wide state).
function(clrvis_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT CLRVIS_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${CLRVIS_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      CLRVIS_SOURCE_DIR="${CLRVIS_SOURCE_ROOT}" CLRVIS_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  # gtest_discover_tests passes a list of labels on as separate arguments (the second would be
  # read as a property name): join them into one label; `ctest -L browser` matches it by regex
  string(REPLACE ";" "+" labels "${labels}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" RUN_SERIAL ${serial}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(actors)
add_subdirectory(learner)
add_subdirectory(labeler)
add_subdirectory(embedder)
add_subdirectory(deploy)
if(CLRVIS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CLRVIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# `cpack -G DEB` in a build folder: build/*/clrvis_VERSION_ARCH.deb of what `cmake --install`
# installs, its Depends the Debian runtime packages of the libraries the binary links
# (dpkg-shlibdeps), so a host needs only `apt install ./clrvis_*.deb`. Build it with the
# `package` preset (deploy/package.sh): without -march=native, it runs on any x86-64 host.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME clrvis)
set(CPACK_PACKAGE_VENDOR "CLRVis developers")
set(CPACK_PACKAGE_CONTACT "CLRVis developers <clrvis@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "reward learning from rankings of clusters of states on a t-SNE map, over Fast DDS")
set(CPACK_PACKAGE_DESCRIPTION
    "CLRVis as a distributed actor/learner system over Fast DDS: MuJoCo actors, a contrastive "
    "embedder with t-SNE maps, simulated, DRLHP and human labelers (a web page), a "
    "Bradley-Terry reward model and PPO, in one binary, clrvis.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# the figures of `clrvis experiment` (not needed on an actor host); Fast DDS's discovery server
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "fastdds-tools")
include(CPack)

