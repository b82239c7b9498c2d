// What the GL passes draw, in length units, with the periodic images across x = 0 / x = Lx
// added so nothing pops at the seam: a disk within R of an edge is drawn a second time one
// box width away; a segment (contact, arrow) joins its ends by the minimum image and, when it
// crosses the seam, is drawn again from the other side. The box is scissored to [0, Lx].
#pragma once
#include <cstdint>
#include <vector>

namespace shearlab {

struct DiskInstance {
  float x, y, radius, theta;
  uint32_t rgba;  // Rgba::packed()
};

struct SegmentInstance {
  float x0, y0, x1, y1;
  float halfWidth;  // length units
  uint32_t rgba;
};

void addDisk(std::vector<DiskInstance>& out, const DiskInstance& d, double Lx);
// A contact between centres (x0, y0) and (x1, y1): the second end moves by the minimum image.
void addContactSegment(std::vector<SegmentInstance>& out, SegmentInstance s, double Lx);
// An arrow from (x, y) along (dx, dy): shaft and two head strokes, each with its images.
void addArrow(std::vector<SegmentInstance>& out, double x, double y, double dx, double dy,
              float halfWidth, uint32_t rgba, double Lx);

}  // namespace shearlab
