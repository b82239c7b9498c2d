# shearlab-gui: the interactive workbench. Its own executable: it links GLFW and the system's
# libGL as GL provider, and must never link OSMesa (shearlab_headless); docs/rendering.md.
find_package(OpenGL QUIET COMPONENTS OpenGL)
find_package(glfw3 QUIET)
if(NOT TARGET shearlab_render OR NOT glfw3_FOUND OR NOT TARGET OpenGL::GL)
  message(STATUS "ui/gui: GLFW (libglfw3-dev), libGL or the renderer missing: no shearlab-gui")
  return()
endif()

add_executable(shearlab-gui
  glfw_window.cc
  gui_main.cc
  frame_stats.cc
  gui_script.cc
  live_plots.cc
  panel_inspect.cc
  panel_parameters.cc
  panel_record.cc
  panel_run.cc
  panel_scenes.cc
  panel_view.cc
  plot_widget.cc
  view_cache.cc
  window_recorder.cc
  workbench.cc
)
set_target_properties(shearlab-gui PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(shearlab-gui PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(shearlab-gui
                           PRIVATE SHEARLAB_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/presets")
target_link_libraries(shearlab-gui PRIVATE shearlab_cli_support shearlab_run shearlab_render
                                           shearlab_imgui glfw OpenGL::GL)
