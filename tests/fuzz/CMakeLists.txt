# The MCAP reader under libFuzzer. The fuzz target is built with Debian's clang (clang-14 and
# libclang-rt-14-dev, installed by deploy/install-deps.sh) beside the main build, whatever
# compiler that uses; a 30 s run is a test (label fuzz), a longer campaign is in the README.
find_program(CLRVIS_FUZZ_CXX NAMES clang++-14 clang++)
if(NOT CLRVIS_FUZZ_CXX)
  message(WARNING "no clang++: the MCAP reader fuzzer is not built (apt install clang-14 libclang-rt-14-dev)")
  return()
endif()
set(fuzz_sources
  ${CLRVIS_SOURCE_ROOT}/tests/fuzz/mcap_reader_fuzz.cc
  ${CLRVIS_SOURCE_ROOT}/core/mcap/reader.cc
  ${CLRVIS_SOURCE_ROOT}/core/mcap/writer.cc
  ${CLRVIS_SOURCE_ROOT}/core/crc32.cc
  ${CLRVIS_SOURCE_ROOT}/core/files.cc
  ${CLRVIS_SOURCE_ROOT}/core/status.cc)
set(fuzz_headers
  ${CLRVIS_SOURCE_ROOT}/core/mcap/mcap.h
  ${CLRVIS_SOURCE_ROOT}/core/mcap/records.h
  ${CLRVIS_SOURCE_ROOT}/core/crc32.h
  ${CLRVIS_SOURCE_ROOT}/core/files.h
  ${CLRVIS_SOURCE_ROOT}/core/status.h)
set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader_fuzz)
add_custom_command(OUTPUT ${fuzzer}
  COMMAND ${CLRVIS_FUZZ_CXX} -std=c++17 -O1 -g -fno-omit-frame-pointer
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I${CLRVIS_SOURCE_ROOT} ${fuzz_sources} -lzstd -o ${fuzzer}
  DEPENDS ${fuzz_sources} ${fuzz_headers}
  COMMENT "Building the MCAP reader fuzzer with ${CLRVIS_FUZZ_CXX}"
  VERBATIM)
add_custom_target(mcap_fuzzer ALL DEPENDS ${fuzzer})

add_executable(mcap_fuzz_seeds make_seeds.cc)
target_compile_options(mcap_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(mcap_fuzz_seeds PRIVATE clrvis_mcap)

add_test(NAME mcap_fuzz_test
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${fuzzer} $<TARGET_FILE:mcap_fuzz_seeds> 30
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mcap_fuzz_test PROPERTIES LABELS fuzz TIMEOUT 180)
