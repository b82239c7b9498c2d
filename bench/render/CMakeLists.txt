# shearlab_render_bench: frames per second at 1024x1024 for 2,000 and 20,000 disks, rendered
# off-screen, read back, and rendered + written as PNG through the FrameRecorder.
if(NOT SHEARLAB_OFFSCREEN_ENABLED)
  message(STATUS "bench/render: off-screen rendering is disabled, renderer benchmark not built")
  return()
endif()
add_executable(shearlab_render_bench bench_render.cc synthetic_snapshot.cc)
target_include_directories(shearlab_render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shearlab_render_bench PRIVATE shearlab_headless benchmark::benchmark)
