# libFuzzer targets for what the project reads from outside: MCAP captures, config YAML, the
# point files of `clrvis tsne` (.npy / CSV), PNG frames, the samples of DDS topics and
# checkpoints. Each is built with Debian's clang (clang-14 and libclang-rt-14-dev, installed by
# deploy/install-deps.sh) from the sources it exercises, beside the main build whatever
# compiler that uses; a 30 s run of each is a test (label fuzz), a longer campaign is in
# bench/RESULTS.md.
find_program(CLRVIS_FUZZ_CXX NAMES clang++-14 clang++)
if(NOT CLRVIS_FUZZ_CXX)
  message(WARNING "no clang++: the fuzzers are not built (apt install clang-14 libclang-rt-14-dev)")
  return()
endif()
set(fuzz_common ${CLRVIS_SOURCE_ROOT}/core/status.cc ${CLRVIS_SOURCE_ROOT}/core/files.cc)
get_target_property(fuzz_idl_dir clrvis_idl INTERFACE_INCLUDE_DIRECTORIES)
set(fuzz_flags -std=c++17 -O1 -g -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    -I${CLRVIS_SOURCE_ROOT} -I${fuzz_idl_dir} -isystem /usr/include/eigen3
    -isystem /usr/include/opencv4)

# clrvis_fuzz_object(FUZZER SOURCE OUT): SOURCE compiled for fuzzing (coverage and sanitizers)
# as its own build step (so they build in parallel). With Ninja once however many fuzzers use
# it; with another generator (Unix Makefiles) once per fuzzer, as a rule's output listed in two
# targets that build in parallel would be made by both at once.
if(CMAKE_GENERATOR MATCHES "Ninja")
  set(fuzz_shared_objects TRUE)
else()
  set(fuzz_shared_objects FALSE)
endif()
function(clrvis_fuzz_object fuzzer source out)
  string(MAKE_C_IDENTIFIER ${source} id)
  if(fuzz_shared_objects)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/obj)
  else()
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/obj/${fuzzer})
    set(id ${fuzzer}_${id})
  endif()
  file(MAKE_DIRECTORY ${dir})  # Ninja makes an output's folder; Make does not
  set(obj ${dir}/${id}.o)
  get_property(done GLOBAL PROPERTY clrvis_fuzz_${id})
  if(NOT done)
    add_custom_command(OUTPUT ${obj}
      COMMAND ${CLRVIS_FUZZ_CXX} ${fuzz_flags} -fsanitize=fuzzer-no-link,address,undefined
              -MD -MF ${obj}.d -c ${source} -o ${obj}
      DEPENDS ${source}
      DEPFILE ${obj}.d
      COMMENT "Compiling ${source} for the fuzzers"
      VERBATIM)
    set_property(GLOBAL PROPERTY clrvis_fuzz_${id} TRUE)
  endif()
  set(${out} ${obj} PARENT_SCOPE)
endfunction()

# clrvis_fuzzer(NAME SOURCES... LIBS ... [AFTER targets]): tests/fuzz/NAME.cc and the sources,
# linked into NAME (AFTER: targets that make some of the sources)
function(clrvis_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;AFTER" ${ARGN})
  set(objects)
  foreach(source ${CLRVIS_SOURCE_ROOT}/tests/fuzz/${name}.cc ${F_SOURCES} ${fuzz_common})
    clrvis_fuzz_object(${name} ${source} obj)
    list(APPEND objects ${obj})
  endforeach()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CLRVIS_FUZZ_CXX} -fsanitize=fuzzer,address,undefined ${objects} ${F_LIBS} -o ${out}
    DEPENDS ${objects}
    COMMENT "Linking the fuzzer ${name}"
    VERBATIM)
  add_custom_target(${name}_build ALL DEPENDS ${out})
  if(F_AFTER)
    add_dependencies(${name}_build ${F_AFTER})
  endif()
endfunction()

clrvis_fuzzer(mcap_reader_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/mcap/reader.cc ${CLRVIS_SOURCE_ROOT}/core/mcap/writer.cc
          ${CLRVIS_SOURCE_ROOT}/core/mcap/compression.cc ${CLRVIS_SOURCE_ROOT}/core/crc32.cc
  LIBS -lzstd -llz4)
clrvis_fuzzer(yaml_config_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/yaml_tree.cc ${CLRVIS_SOURCE_ROOT}/core/yaml_fields.cc
  LIBS -lyaml-cpp)
clrvis_fuzzer(matrix_file_fuzz SOURCES ${CLRVIS_SOURCE_ROOT}/embedder/npy.cc)
clrvis_fuzzer(png_frame_fuzz
  SOURCES ${CLRVIS_SOURCE_ROOT}/core/image.cc
  LIBS -lopencv_imgcodecs -lopencv_imgproc -lopencv_core)

# what a hostile participant can publish, through the learner loop, the actor's policy and the
# embedder's reward net and frame collector (the generated DDS types compiled here too)
file(GLOB dds_fuzz_learner ${CLRVIS_SOURCE_ROOT}/learner/*.cc)
list(FILTER dds_fuzz_learner EXCLUDE REGEX "_test\\.cc$|learner_node\\.cc$")
file(GLOB dds_fuzz_nn ${CLRVIS_SOURCE_ROOT}/core/nn/*.cc)
list(FILTER dds_fuzz_nn EXCLUDE REGEX "_test\\.cc$")
set(dds_fuzz_core status task_spec yaml_tree yaml_fields config binary_io feedback rollout_chunk
    node_report ranking_log durable_lines state_observations crc32 build_info thread_pool
    actor_identities)
list(TRANSFORM dds_fuzz_core PREPEND ${CLRVIS_SOURCE_ROOT}/core/)
list(TRANSFORM dds_fuzz_core APPEND .cc)
list(REMOVE_ITEM dds_fuzz_core ${fuzz_common})
set(dds_fuzz_msgs feedback_msg node_status_msg rollout_msg sampling_msg weights_msg)
list(TRANSFORM dds_fuzz_msgs PREPEND ${CLRVIS_SOURCE_ROOT}/core/dds/)
list(TRANSFORM dds_fuzz_msgs APPEND .cc)
clrvis_fuzzer(dds_message_fuzz
  SOURCES ${dds_fuzz_learner} ${dds_fuzz_nn} ${dds_fuzz_core} ${dds_fuzz_msgs}
          ${fuzz_idl_dir}/idl/clrvis.cxx ${CLRVIS_SOURCE_ROOT}/embedder/round_collector.cc
          ${CLRVIS_SOURCE_ROOT}/core/image.cc
  LIBS -lyaml-cpp -lfastcdr -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -lpthread
  AFTER clrvis_idl)

# the checkpoints a resumed run reads: the learner's through ClrvisLoop, the embedder's
file(GLOB checkpoint_fuzz_embedder ${CLRVIS_SOURCE_ROOT}/embedder/*.cc)
list(FILTER checkpoint_fuzz_embedder EXCLUDE REGEX "_test\\.cc$|embedder_node\\.cc$")
clrvis_fuzzer(checkpoint_fuzz
  SOURCES ${dds_fuzz_learner} ${dds_fuzz_nn} ${dds_fuzz_core} ${checkpoint_fuzz_embedder}
          ${CLRVIS_SOURCE_ROOT}/core/image.cc
  LIBS -lyaml-cpp -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -lpthread)

add_executable(mcap_fuzz_seeds make_seeds.cc)
target_compile_options(mcap_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(mcap_fuzz_seeds PRIVATE clrvis_mcap)
add_executable(dds_fuzz_seeds make_dds_seeds.cc)
target_compile_options(dds_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(dds_fuzz_seeds PRIVATE clrvis_dds clrvis_nn clrvis_image)
add_executable(checkpoint_fuzz_seeds make_checkpoint_seeds.cc)
target_compile_options(checkpoint_fuzz_seeds PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(checkpoint_fuzz_seeds PRIVATE clrvis_learner clrvis_embedder)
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
add_test(NAME dds_message_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/dds_message_fuzz 30 ${fuzz_bin}/work-dds
          $<TARGET_FILE:dds_fuzz_seeds> -)
add_test(NAME checkpoint_fuzz_test
  COMMAND sh ${fuzz_dir}/run_fuzz.sh ${fuzz_bin}/checkpoint_fuzz 30 ${fuzz_bin}/work-checkpoint
          $<TARGET_FILE:checkpoint_fuzz_seeds> -)
set_tests_properties(mcap_fuzz_test yaml_fuzz_test matrix_fuzz_test png_fuzz_test
  dds_message_fuzz_test checkpoint_fuzz_test
  PROPERTIES LABELS fuzz TIMEOUT 180)
