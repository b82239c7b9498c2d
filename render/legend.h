// Draws a colour mode's Legend (colour bar with ticks and units, or a key of swatches) into the
// legend band of the frame, with ImGui draw lists.
#pragma once
#include "color_mode.h"
#include "scene_layout.h"

struct ImDrawList;
struct ImFont;

namespace shearlab {

constexpr Rgba kTextColor = Rgba::hex(0x1a1a1a);

void drawLegend(ImDrawList& draw, ImFont& font, const Legend& legend, const FrameLayout& layout,
                float originX, float originY);

}  // namespace shearlab
