# libFuzzer targets for what the project reads from outside: MCAP captures, config YAML, the
# point files of `clrvis tsne` (.npy / CSV) and PNG frames. Each is built with Debian's clang
# (clang-14 and libclang-rt-14-dev, installed by deploy/install-deps.sh) from the sources it
# exercises, beside the main build whatever compiler that uses; a 30 s run of each is a test
# (label fuzz), a longer campaign is in bench/RESULTS.md.
find_program(CLRVIS_FUZZ_CXX NAMES clang++-14 clang++)
if(NOT CLRVIS_FUZZ_CXX)
  message(WARNING "no clang++: the fuzzers are not built (apt install clang-14 libclang-rt-14-dev)")
  return()
endif()
set(fuzz_common ${CLRVIS_SOURCE_ROOT}/core/status.cc ${CLRVIS_SOURCE_ROOT}/core/files.cc)
file(GLOB fuzz_headers ${CLRVIS_SOURCE_ROOT}/core/*.h ${CLRVIS_SOURCE_ROOT}/core/mcap/*.h
     ${CLRVIS_SOURCE_ROOT}/embedder/npy.h)

# clrvis_fuzzer(NAME SOURCES... LIBS ...): tests/fuzz/NAME.cc and the sources, built into NAME
function(clrvis_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  set(sources ${CLRVIS_SOURCE_ROOT}/tests/fuzz/${name}.cc ${F_SOURCES} ${fuzz_common})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CLRVIS_FUZZ_CXX} -std=c++17 -O1 -g -fno-omit-frame-pointer
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            -I${CLRVIS_SOURCE_ROOT} -isystem /usr/include/eigen3 -isystem /usr/include/opencv4
            ${sources} ${F_LIBS} -o ${out}
    DEPENDS ${sources} ${fuzz_headers}
    COMMENT "Building the fuzzer ${name} with ${CLRVIS_FUZZ_CXX}"
    VERBATIM)
  add_custom_target(${name}_build ALL DEPENDS ${out})
endfunction()

clrvis_fuzzer(mcap_reader_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/mcap/reader.cc ${CLRVIS_SOURCE_ROOT}/core/mcap/writer.cc
          ${CLRVIS_SOURCE_ROOT}/core/crc32.cc
  LIBS -lzstd)
clrvis_fuzzer(yaml_config_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/yaml_tree.cc ${CLRVIS_SOURCE_ROOT}/core/yaml_fields.cc
  LIBS -lyaml-cpp)
clrvis_fuzzer(matrix_file_fuzz SOURCES ${CLRVIS_SOURCE_ROOT}/embedder/npy.cc)
clrvis_fuzzer(png_frame_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/image.cc
  LIBS -lopencv_imgcodecs -lopencv_imgproc -lopencv_core)

add_executable(mcap_fuzz_seeds make_seeds.cc)
target_compile_options(mcap_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(mcap_fuzz_seeds PRIVATE clrvis_mcap)
add_executable(png_fuzz_seeds make_png_seeds.cc)
target_compile_options(png_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(png_fuzz_seeds PRIVATE clrvis_image)

# run_fuzz.sh FUZZER SECONDS WORK SEEDS DICT: SEEDS a program writing seeds into a folder, or a
# folder of them; DICT a libFuzzer dictionary or "-"
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME mcap_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/mcap_reader_fuzz 30 ${fuzz_bin}/work-mcap
          $<TARGET_FILE:mcap_fuzz_seeds> ${fuzz_dir}/mcap.dict)
add_test(NAME yaml_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/yaml_config_fuzz 30 ${fuzz_bin}/work-yaml
          ${CLRVIS_SOURCE_ROOT}/deploy/configs ${fuzz_dir}/yaml.dict)
add_test(NAME matrix_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/matrix_file_fuzz 30 ${fuzz_bin}/work-matrix
          ${fuzz_dir}/matrix_seeds -)
add_test(NAME png_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/png_frame_fuzz 30 ${fuzz_bin}/work-png
          $<TARGET_FILE:png_fuzz_seeds> -)
set_tests_properties(mcap_fuzz_test yaml_fuzz_test matrix_fuzz_test png_fuzz_test
  PROPERTIES LABELS fuzz TIMEOUT 180)
