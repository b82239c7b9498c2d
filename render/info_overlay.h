// The text header of a frame: scene (preset) name, phase, strain, and the latest sample's
// mu, phi, J and chi when the snapshot carries one, written as Greek letters when the font
// has them (`glyphs`, fonts.h).
#pragma once
#include <string>
#include <vector>

#include "engine/run/snapshot.h"
#include "fonts.h"
#include "scene_layout.h"

struct ImDrawList;
struct ImFont;

namespace shearlab {

std::vector<std::string> overlayLines(const Snapshot& s, Glyphs glyphs = Glyphs::Ascii);
void drawOverlay(ImDrawList& draw, ImFont& font, const std::vector<std::string>& lines,
                 const FrameLayout& layout, float originX, float originY);

}  // namespace shearlab
