# render/: two libraries.
#   shearlab_render    draws a Snapshot into whatever OpenGL context is current (disks in one draw,
#                      contact segments, colour modes, ImGui text and legends) and writes PNGs.
#                      It calls plain GL and links NO GL provider: each executable links its own
#                      (docs/rendering.md explains why).
#   shearlab_headless  frames without a screen: OSMesa context, `renderSnapshotToPng`,
#                      `FrameRecorder`. Always built; when OSMesa is missing it is built from
#                      headless_disabled.cc and every entry point reports why at run time.
find_package(Threads REQUIRED)
find_package(PkgConfig QUIET)
find_package(PNG QUIET)
find_path(SHEARLAB_GL_INCLUDE_DIR GL/glext.h)
find_path(SHEARLAB_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(SHEARLAB_IMGUI_LIBRARY imgui)
find_library(SHEARLAB_STB_LIBRARY stb)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()

set(render_missing "")
if(NOT PNG_FOUND)
  list(APPEND render_missing "libpng (libpng-dev)")
endif()
if(NOT SHEARLAB_GL_INCLUDE_DIR)
  list(APPEND render_missing "OpenGL headers (mesa-common-dev)")
endif()
if(NOT SHEARLAB_IMGUI_INCLUDE_DIR OR NOT SHEARLAB_IMGUI_LIBRARY OR NOT SHEARLAB_STB_LIBRARY)
  list(APPEND render_missing "Dear ImGui (libimgui-dev)")
endif()

option(SHEARLAB_OFFSCREEN "Headless frames through OSMesa (shearlab render, run --frames)" ${OSMESA_FOUND})

set(offscreen_enabled OFF)
if(render_missing)
  string(REPLACE ";" ", " render_missing_text "${render_missing}")
  set(disabled_reason
      "this shearlab was built without ${render_missing_text}: install them and reconfigure")
  message(STATUS "render/: ${render_missing_text} not found: the renderer is not built and "
                 "frames are disabled")
elseif(SHEARLAB_OFFSCREEN AND NOT OSMESA_FOUND)
  set(disabled_reason
      "this shearlab was built without OSMesa: install libosmesa6-dev and reconfigure")
  message(WARNING "SHEARLAB_OFFSCREEN is ON but OSMesa (pkg-config 'osmesa', package "
                  "libosmesa6-dev) was not found: frames are disabled")
elseif(NOT SHEARLAB_OFFSCREEN)
  set(disabled_reason
      "this shearlab was built with SHEARLAB_OFFSCREEN=OFF: reconfigure with -DSHEARLAB_OFFSCREEN=ON")
  message(STATUS "render/: SHEARLAB_OFFSCREEN=OFF: frames are disabled")
else()
  set(offscreen_enabled ON)
  message(STATUS "render/: off-screen frames through OSMesa ${OSMESA_VERSION}")
endif()
# Read by tests/render and bench/render, which need a working off-screen context.
set(SHEARLAB_OFFSCREEN_ENABLED ${offscreen_enabled} CACHE INTERNAL "OSMesa frames are built")

if(NOT render_missing)
  add_library(shearlab_imgui INTERFACE)
  target_include_directories(shearlab_imgui SYSTEM INTERFACE ${SHEARLAB_IMGUI_INCLUDE_DIR})
  target_link_libraries(shearlab_imgui INTERFACE ${SHEARLAB_IMGUI_LIBRARY} ${SHEARLAB_STB_LIBRARY})

  add_library(shearlab_render STATIC
    color_mode_registry.cc
    colormaps.cc
    disk_pass.cc
    fonts.cc
    frame_files.cc
    imgui_layer.cc
    info_overlay.cc
    legend.cc
    mode_clusters.cc
    mode_contacts.cc
    mode_flow.cc
    mode_plain.cc
    mode_rigidity.cc
    mode_support.cc
    periodic_images.cc
    plot.cc
    png_io.cc
    read_pixels.cc
    renderer.cc
    rolling_clusters.cc
    scene_layout.cc
    segment_pass.cc
    shader_program.cc
  )
  target_include_directories(shearlab_render SYSTEM PUBLIC ${SHEARLAB_GL_INCLUDE_DIR})
  # The text font (render/fonts.h): DejaVu Sans for Greek letters and symbols, read at run time
  # ($SHEARLAB_FONT overrides); without it text falls back to ImGui's ASCII font.
  find_file(SHEARLAB_FONT_FILE DejaVuSans.ttf
            PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/TTF /usr/share/fonts/dejavu
            NO_DEFAULT_PATH)
  if(SHEARLAB_FONT_FILE)
    message(STATUS "render/: text font ${SHEARLAB_FONT_FILE}")
    set(shearlab_font ${SHEARLAB_FONT_FILE})
  else()
    message(STATUS "render/: DejaVuSans.ttf (fonts-dejavu-core) not found: legends fall back to "
                   "ASCII names (mu, phi) until it is installed")
    set(shearlab_font /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
  endif()
  set_source_files_properties(fonts.cc PROPERTIES COMPILE_DEFINITIONS
                              "SHEARLAB_DEFAULT_FONT=\"${shearlab_font}\"")
  target_link_libraries(shearlab_render PUBLIC shearlab_engine PNG::PNG PRIVATE shearlab_imgui)
endif()

add_library(shearlab_headless STATIC frame_recorder.cc frame_settings.cc)
target_link_libraries(shearlab_headless PUBLIC shearlab_engine Threads::Threads)
if(offscreen_enabled)
  target_sources(shearlab_headless PRIVATE headless.cc offscreen_context.cc)
  # OSMesa is the GL provider of every executable that links shearlab_headless.
  target_link_libraries(shearlab_headless PUBLIC shearlab_render PkgConfig::OSMESA)
else()
  target_sources(shearlab_headless PRIVATE headless_disabled.cc)
  # A generated header, not a -D: the reason holds quotes, '=' and parentheses.
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/frames_disabled_reason.h
       CONTENT "#define SHEARLAB_FRAMES_DISABLED_REASON \"${disabled_reason}\"\n")
  target_include_directories(shearlab_headless PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()
