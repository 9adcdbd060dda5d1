# Benchmarks. Results and the commands that produced them: bench/RESULTS.md.
add_executable(env_bench env_bench.cc)
target_compile_options(env_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(env_bench PRIVATE clrvis_actors benchmark::benchmark)

add_executable(ppo_bench ppo_bench.cc)
target_compile_options(ppo_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(ppo_bench PRIVATE clrvis_deploy clrvis_learner clrvis_actors)

add_executable(embedder_bench embedder_bench.cc)
target_compile_options(embedder_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(embedder_bench PRIVATE clrvis_embedder clrvis_learner clrvis_labeler clrvis_actors)

# the encoder's budget on recorded rounds of real runs (issue 35)
add_executable(encoder_budget encoder_budget.cc)
target_compile_options(encoder_budget PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(encoder_budget PRIVATE clrvis_deploy clrvis_capture clrvis_embedder
  clrvis_labeler)

add_executable(ward_bench ward_bench.cc)
target_compile_options(ward_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(ward_bench PRIVATE clrvis_labeler clrvis_embedder)

add_executable(dds_bench dds_bench.cc)
target_compile_options(dds_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(dds_bench PRIVATE clrvis_dds clrvis_security)

add_executable(mcap_bench mcap_bench.cc)
target_compile_options(mcap_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(mcap_bench PRIVATE clrvis_mcap)

# the study rebuilds a recorded run's maps bit for bit at the run's own budget (the committed
# capture's: 10 steps), so what it measures at other budgets is what the embedder would build
add_test(NAME encoder_budget_rebuilds_the_captured_maps
  COMMAND sh -c "[ \"$($<TARGET_FILE:encoder_budget> --config ${CLRVIS_SOURCE_ROOT}/tests/data/captures/reacher.yaml ${CLRVIS_SOURCE_ROOT}/tests/data/captures/round.mcap --rounds 0,1 --budgets 10 --threads 1 | grep -c 'same map as the run')\" = 2 ]")
set_tests_properties(encoder_budget_rebuilds_the_captured_maps PROPERTIES LABELS "integration")
