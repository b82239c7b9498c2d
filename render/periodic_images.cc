#include "periodic_images.h"

#include <cmath>

namespace shearlab {
namespace {

// Adds `s` and, if it leaves [0, Lx], its copy shifted back into the box.
void addWithImage(std::vector<SegmentInstance>& out, const SegmentInstance& s, double Lx) {
  out.push_back(s);
  const float lo = std::fmin(s.x0, s.x1) - s.halfWidth, hi = std::fmax(s.x0, s.x1) + s.halfWidth;
  float shift = 0;
  if (lo < 0) shift = float(Lx);
  if (hi > Lx) shift = -float(Lx);
  if (shift == 0) return;
  SegmentInstance image = s;
  image.x0 += shift, image.x1 += shift;
  out.push_back(image);
}

}  // namespace

void addDisk(std::vector<DiskInstance>& out, const DiskInstance& d, double Lx) {
  out.push_back(d);
  if (d.x < d.radius) {
    out.push_back(d);
    out.back().x += float(Lx);
  } else if (d.x > Lx - d.radius) {
    out.push_back(d);
    out.back().x -= float(Lx);
  }
}

void addContactSegment(std::vector<SegmentInstance>& out, SegmentInstance s, double Lx) {
  const double dx = s.x1 - s.x0;
  s.x1 = float(s.x0 + dx - Lx * std::round(dx / Lx));
  addWithImage(out, s, Lx);
}

void addArrow(std::vector<SegmentInstance>& out, double x, double y, double dx, double dy,
              float halfWidth, uint32_t rgba, double Lx) {
  const double len = std::hypot(dx, dy);
  if (!(len > 0)) return;
  const double ux = dx / len, uy = dy / len, head = 0.3 * len;
  const double tipX = x + dx, tipY = y + dy;
  auto stroke = [&](double x0, double y0, double x1, double y1) {
    addWithImage(out, {float(x0), float(y0), float(x1), float(y1), halfWidth, rgba}, Lx);
  };
  stroke(x, y, tipX, tipY);
  // Head strokes at +-30 degrees from the reversed direction.
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  stroke(tipX, tipY, tipX - head * (ux * c - uy * s), tipY - head * (uy * c + ux * s));
  stroke(tipX, tipY, tipX - head * (ux * c + uy * s), tipY - head * (uy * c - ux * s));
}

}  // namespace shearlab
