# The command line: `shearlab run | analyse | render | schema | version`.
add_library(shearlab_cli STATIC analyse_command.cc cli_args.cc progress.cc render_command.cc run_command.cc schema_command.cc
                                signals.cc)
target_link_libraries(shearlab_cli PUBLIC shearlab_io shearlab_headless)

add_executable(shearlab main.cc)
set_target_properties(shearlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(shearlab PRIVATE shearlab_cli)
