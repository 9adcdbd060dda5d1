# deploy: the `clrvis` binary (one subcommand per role or tool), configs and DDS profiles.
add_executable(clrvis clrvis_main.cc cmd_env.cc)
target_compile_options(clrvis PRIVATE ${CLRVIS_WARNINGS})
target_link_libraries(clrvis PRIVATE clrvis_actors clrvis_dds clrvis_core CLI11::CLI11)
