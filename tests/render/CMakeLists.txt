# Renderer tests: off-screen through OSMesa, so they run in CI with no DISPLAY.
if(NOT SHEARLAB_OFFSCREEN_ENABLED)
  message(STATUS "tests/render: off-screen rendering is disabled, renderer tests not built")
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

# The fixed scenes of the golden images, shared by the test and the regeneration tool.
add_library(shearlab_render_test_support STATIC golden_scene.cc render_fixture.cc)
target_include_directories(shearlab_render_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shearlab_render_test_support PUBLIC shearlab_headless)

add_executable(shearlab_render_tests
  test_color_modes.cc
  test_fonts.cc
  test_frame_recorder.cc
  test_golden_images.cc
  test_periodic_images.cc
  test_plot.cc
  test_png_io.cc
  test_render_command.cc
  test_render_pixels.cc
  test_render_view.cc
  test_run_frames.cc
  ${PROJECT_SOURCE_DIR}/ui/render_command.cc
  ${PROJECT_SOURCE_DIR}/ui/cli_args.cc
)
target_link_libraries(shearlab_render_tests PRIVATE
  shearlab_render_test_support shearlab_io shearlab_imgui GTest::gtest GTest::gtest_main)
target_compile_definitions(shearlab_render_tests PRIVATE
  SHEARLAB_BINARY="$<TARGET_FILE:shearlab>"
  SHEARLAB_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SHEARLAB_GOLDEN_FAILURES="${CMAKE_CURRENT_BINARY_DIR}/golden-failures")
add_dependencies(shearlab_render_tests shearlab)
gtest_discover_tests(shearlab_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Deliberate regeneration of the golden images (never done by a test):
#   build-dir/tests/render/shearlab_render_goldens tests/render/data
add_executable(shearlab_render_goldens render_goldens.cc)
target_link_libraries(shearlab_render_goldens PRIVATE shearlab_render_test_support)
