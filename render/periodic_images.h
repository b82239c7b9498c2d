// What the GL passes draw, in length units, with the periodic images across x = 0 / x = Lx
// added so nothing pops at the seam: a disk within R of an edge is drawn a second time one
// box width away; a segment (contact, arrow) joins its ends by the minimum image and, when it
// crosses the seam, is drawn again from the other side. The box is scissored to [0, Lx].
// A view wider than the box (ViewOptions::periodicImages) instead takes every copy, shifted by
// a multiple of Lx, that meets the x range it shows.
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

// Which images to add: a bare Lx means the seam images of a view scissored to [0, Lx].
struct XImages {
  XImages(double Lx) : Lx(Lx) {}  // NOLINT(google-explicit-constructor): the common case
  // Every copy that meets x in [lo, hi].
  static XImages covering(double Lx, double lo, double hi);
  // A Lees-Edwards box [yLo, yLo + H): also the copies one box up and down, shifted along x
  // by +offset and -offset, for disks and contacts within reach of the y seam.
  XImages sheared(double yLo, double H, double offset) const;
  double Lx;
  bool every = false;
  double lo = 0, hi = 0;
  bool leesEdwards = false;
  double yLo = 0, H = 0, offset = 0;
};

void addDisk(std::vector<DiskInstance>& out, const DiskInstance& d, const XImages& images);
// A contact between centres (x0, y0) and (x1, y1): the second end moves by the minimum image.
void addContactSegment(std::vector<SegmentInstance>& out, SegmentInstance s, const XImages& images);
// An arrow from (x, y) along (dx, dy): shaft and two head strokes, each with its images.
void addArrow(std::vector<SegmentInstance>& out, double x, double y, double dx, double dy,
              float halfWidth, uint32_t rgba, const XImages& images);

}  // namespace shearlab
