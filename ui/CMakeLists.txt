# The command line: `shearlab run | analyse | render | plot | schema | version`.
add_library(shearlab_cli STATIC analyse_command.cc cli_args.cc progress.cc render_command.cc
                                run_command.cc schema_command.cc signals.cc)
target_link_libraries(shearlab_cli PUBLIC shearlab_run shearlab_headless)
# `plot` draws on the CPU with the renderer's PNG writer and font; it needs no GL context, only
# the renderer's library (absent when GL or ImGui are missing).
if(TARGET shearlab_render)
  target_sources(shearlab_cli PRIVATE plot_command.cc)
  target_link_libraries(shearlab_cli PUBLIC shearlab_render)
  target_compile_definitions(shearlab_cli PUBLIC SHEARLAB_HAVE_PLOT=1)
endif()

add_executable(shearlab main.cc)
set_target_properties(shearlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(shearlab PRIVATE shearlab_cli)
