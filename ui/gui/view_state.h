// What the main view shows: the colour mode and its options, and the renderer's view options
// (zoom, pan, images, what to draw). The window's panels and its script edit one of these.
#pragma once
#include <string>

#include "render/renderer.h"

namespace shearlab {

struct ViewState {
  std::string colorMode = "contacts";
  ColorModeOptions mode;  // arrows, colour bar range
  ViewOptions view;       // zoom, centre, periodic images, contacts, marks, walls
  int selected = -1;      // disk id clicked in the view (-1: none)

  RenderOptions renderOptions() const {
    RenderOptions o;
    o.mode = mode;
    o.view = view;
    return o;
  }
  void resetZoom() {
    view.zoom = 1;
    view.centerX = view.centerY = NAN;
  }
};

}  // namespace shearlab
