# The command line: `shearlab run | analyse | render | plot | figures | schema | version`.
# Argument parsing, stop signals and finding presets by name: shared with the window, which
# must not link the rest.
add_library(shearlab_cli_support STATIC cli_args.cc preset_lookup.cc signals.cc)
target_include_directories(shearlab_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
# Where `shearlab run NAME` looks (ui/preset_lookup.h): the installed presets, relative to the
# executable's folder (SHEARLAB_PRESETS_FROM_BINDIR, set by the top-level CMakeLists.txt from
# the install layout), then this source tree's.
set_source_files_properties(preset_lookup.cc PROPERTIES COMPILE_DEFINITIONS
  "SHEARLAB_INSTALLED_PRESETS=\"${SHEARLAB_PRESETS_FROM_BINDIR}\";SHEARLAB_SOURCE_PRESETS=\"${PROJECT_SOURCE_DIR}/presets\"")

add_library(shearlab_cli STATIC analyse_command.cc estimate_command.cc figures_command.cc
                                gui_launcher.cc progress.cc render_command.cc replay_command.cc
                                run_command.cc slurm_script.cc sweep_command.cc sweep_runner.cc
                                schema_command.cc)
# Where `shearlab figures` finds its Python script (ui/figures_command.h): installed relative to
# the executable, then the source tree's tools/figures.
set_source_files_properties(figures_command.cc PROPERTIES COMPILE_DEFINITIONS
  "SHEARLAB_INSTALLED_FIGURES=\"${SHEARLAB_FIGURES_FROM_BINDIR}\";SHEARLAB_SOURCE_FIGURES=\"${PROJECT_SOURCE_DIR}/tools/figures\"")
target_link_libraries(shearlab_cli PUBLIC shearlab_cli_support shearlab_run shearlab_headless)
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

add_subdirectory(gui)
