#include "info_overlay.h"

#include <cmath>
#include <cstdio>

#include "imgui.h"
#include "legend.h"

namespace shearlab {

std::vector<std::string> overlayLines(const Snapshot& s, Glyphs g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s   %s   strain %.3f   %zu grains",
                s.scene.empty() ? "(unnamed scene)" : s.scene.c_str(), phaseName(s.phase), s.strain,
                s.size());
  std::vector<std::string> lines = {buf};
  if (s.latest) {
    const Sample& m = *s.latest;
    const std::string format = withSymbols("{mu} %.3f  {phi} %.3f  J %.3g  {chi} %.3f", g);
    std::snprintf(buf, sizeof buf, format.c_str(), m.mu, m.phi, m.J, m.chi);
    std::string line = buf;
    if (std::abs(m.strain - s.strain) > 5e-3) {  // say when the sample is older than the frame
      std::snprintf(buf, sizeof buf, "  (sample at %.3f)", m.strain);
      line += buf;
    }
    lines.push_back(line);
  } else {
    lines.push_back(withSymbols("no sample yet: {mu}, {phi}, J, {chi} unknown", g));
  }
  return lines;
}

void drawOverlay(ImDrawList& draw, ImFont& font, const std::vector<std::string>& lines,
                 const FrameLayout& layout, float originX, float originY) {
  const float f = layout.fontPixels;
  float y = originY + layout.header.y + 0.4f * f;
  for (const auto& line : lines) {
    draw.AddText(&font, f, ImVec2(originX + layout.header.x + f, y),
                 IM_COL32(kTextColor.r, kTextColor.g, kTextColor.b, 255), line.c_str());
    y += 1.25f * f;
  }
}

}  // namespace shearlab
