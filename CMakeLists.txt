cmake_minimum_required(VERSION 3.25)
project(shearlab VERSION 0.1.0 DESCRIPTION "Dense frictional suspension flows in 2D" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(SHEARLAB_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(SHEARLAB_TESTS "Build the GoogleTest suite" ON)
option(SHEARLAB_BENCH "Build Google Benchmark kernels (if the library is found)" ON)
option(SHEARLAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(SHEARLAB_NATIVE)
  add_compile_options(-march=native)
endif()
if(SHEARLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)

# Install layout (cmake --install BUILD --prefix P): P/bin/shearlab and shearlab-gui,
# P/share/shearlab/presets, P/share/shearlab/figures (the Python of `shearlab figures`),
# P/share/man/man1/shearlab.1. The executables find the presets and the figures script
# relative to their own folder, so the tree can be installed under any prefix.
include(GNUInstallDirs)
set(SHEARLAB_PRESETS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/shearlab/presets)
file(RELATIVE_PATH SHEARLAB_PRESETS_FROM_BINDIR /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${SHEARLAB_PRESETS_INSTALL_DIR})
set(SHEARLAB_FIGURES_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/shearlab/figures)
file(RELATIVE_PATH SHEARLAB_FIGURES_FROM_BINDIR /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${SHEARLAB_FIGURES_INSTALL_DIR})

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(ui)

install(TARGETS shearlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET shearlab-gui)  # only where GLFW was found; OPTIONAL: when it was built
  install(TARGETS shearlab-gui RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} OPTIONAL)
endif()
install(DIRECTORY presets/ DESTINATION ${SHEARLAB_PRESETS_INSTALL_DIR} FILES_MATCHING PATTERN "*.json")
install(DIRECTORY tools/figures/ DESTINATION ${SHEARLAB_FIGURES_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

# The man page, generated from the help at build time: help2man on `shearlab --help` and
# `--version`, with every subcommand's own --help as the COMMANDS section (ui/man/).
find_program(SHEARLAB_HELP2MAN help2man)
if(SHEARLAB_HELP2MAN)
  set(man_page ${PROJECT_BINARY_DIR}/shearlab.1)
  set(man_include ${PROJECT_BINARY_DIR}/shearlab-commands.h2m)
  set(man_depends shearlab ui/man/commands_h2m.cmake ui/man/shearlab.h2m)
  if(TARGET shearlab-gui)
    list(APPEND man_depends shearlab-gui)  # `shearlab gui --help` is the window's own help
  endif()
  add_custom_command(
    OUTPUT ${man_page}
    COMMAND ${CMAKE_COMMAND} -DSHEARLAB=$<TARGET_FILE:shearlab>
            -DSTATIC=${PROJECT_SOURCE_DIR}/ui/man/shearlab.h2m -DOUT=${man_include}
            -P ${PROJECT_SOURCE_DIR}/ui/man/commands_h2m.cmake
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
            ${SHEARLAB_HELP2MAN} --no-info --section=1 --include=${man_include}
            --output=${man_page} $<TARGET_FILE:shearlab>
    DEPENDS ${man_depends}
    COMMENT "Generating the man page shearlab.1 with help2man"
    VERBATIM)
  add_custom_target(shearlab_man ALL DEPENDS ${man_page})
  install(FILES ${man_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  message(STATUS "man page: shearlab.1 from the help (help2man), installed to "
                 "${CMAKE_INSTALL_MANDIR}/man1")
else()
  message(STATUS "help2man not found (Debian package help2man): no man page is generated or "
                 "installed")
endif()

if(SHEARLAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TARGET shearlab_render)
    add_subdirectory(tests/render)
  endif()
endif()
if(SHEARLAB_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
    if(TARGET shearlab_render)
      add_subdirectory(bench/render)
    endif()
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
