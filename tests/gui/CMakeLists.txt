# The window under a virtual display (xvfb-run): a scripted session, its screenshots and log.
option(SHEARLAB_GUI_TESTS "Window tests under xvfb-run (off in the sanitizer builds)" ON)
if(NOT SHEARLAB_GUI_TESTS)
  return()
endif()
if(NOT TARGET shearlab-gui)
  message(STATUS "tests/gui: no shearlab-gui, window tests not built")
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(shearlab_gui_tests test_gui_window.cc)
target_include_directories(shearlab_gui_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(shearlab_gui_tests PRIVATE shearlab_run shearlab_render GTest::gtest
                                                 GTest::gtest_main)
target_compile_definitions(shearlab_gui_tests PRIVATE
  SHEARLAB_BINARY="$<TARGET_FILE:shearlab>"
  SHEARLAB_PRESETS="${PROJECT_SOURCE_DIR}/presets")
add_dependencies(shearlab_gui_tests shearlab shearlab-gui)
gtest_discover_tests(shearlab_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
