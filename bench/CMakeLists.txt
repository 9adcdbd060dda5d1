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

add_executable(ward_bench ward_bench.cc)
target_compile_options(ward_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(ward_bench PRIVATE clrvis_labeler clrvis_embedder)

add_executable(dds_bench dds_bench.cc)
target_compile_options(dds_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(dds_bench PRIVATE clrvis_dds clrvis_keystore)

add_executable(mcap_bench mcap_bench.cc)
target_compile_options(mcap_bench PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(mcap_bench PRIVATE clrvis_mcap)
