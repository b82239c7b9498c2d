#include "periodic_images.h"

#include <cmath>

namespace shearlab {
namespace {

void shiftX(DiskInstance& d, float by) {
  d.x += by;
}
void shiftX(SegmentInstance& s, float by) {
  s.x0 += by, s.x1 += by;
}

// Copies of `item` (spanning [lo, hi] in x) shifted by k Lx that meet [im.lo, im.hi].
template <class Item>
void addCopies(std::vector<Item>& out, const Item& item, double lo, double hi, const XImages& im) {
  const double first = std::ceil((im.lo - hi) / im.Lx), last = std::floor((im.hi - lo) / im.Lx);
  if (!(last - first < 1000)) return;  // not a view of this box (NaN, or Lx far too small)
  for (double k = first; k <= last; ++k) {
    out.push_back(item);
    shiftX(out.back(), float(k * im.Lx));
  }
}

// Adds `s` and, if it leaves [0, Lx], its copy shifted back into the box.
void addWithImage(std::vector<SegmentInstance>& out, const SegmentInstance& s, const XImages& im) {
  const float lo = std::fmin(s.x0, s.x1) - s.halfWidth, hi = std::fmax(s.x0, s.x1) + s.halfWidth;
  if (im.every) return addCopies(out, s, lo, hi, im);
  const double Lx = im.Lx;
  out.push_back(s);
  float shift = 0;
  if (lo < 0) shift = float(Lx);
  if (hi > Lx) shift = -float(Lx);
  if (shift == 0) return;
  SegmentInstance image = s;
  image.x0 += shift, image.x1 += shift;
  out.push_back(image);
}

}  // namespace

XImages XImages::sheared(double yLo, double H, double offset) const {
  XImages im = *this;
  im.leesEdwards = true, im.yLo = yLo, im.H = H, im.offset = offset;
  return im;
}

XImages XImages::covering(double Lx, double lo, double hi) {
  XImages im(Lx);
  im.every = true, im.lo = lo, im.hi = hi;
  return im;
}

void addDisk(std::vector<DiskInstance>& out, const DiskInstance& d, const XImages& im) {
  if (im.leesEdwards) {  // the copy across the y seam, then the x images of both
    XImages flat = im;
    flat.leesEdwards = false;
    addDisk(out, d, flat);
    const double up = d.y - im.yLo < d.radius ? 1 : (im.yLo + im.H - d.y < d.radius ? -1 : 0);
    if (up == 0) return;
    DiskInstance copy = d;
    copy.x += float(up * im.offset - im.Lx * std::floor((d.x + up * im.offset) / im.Lx));
    copy.y += float(up * im.H);
    return addDisk(out, copy, flat);
  }
  if (im.every) return addCopies(out, d, d.x - d.radius, d.x + d.radius, im);
  const double Lx = im.Lx;
  out.push_back(d);
  if (d.x < d.radius) {
    out.push_back(d);
    out.back().x += float(Lx);
  } else if (d.x > Lx - d.radius) {
    out.push_back(d);
    out.back().x -= float(Lx);
  }
}

void addContactSegment(std::vector<SegmentInstance>& out, SegmentInstance s, const XImages& im) {
  if (im.leesEdwards) {  // a contact across the y seam: to j's nearest image, and back
    XImages flat = im;
    flat.leesEdwards = false;
    const double up = -std::round((s.y1 - s.y0) / im.H);
    if (up == 0) return addContactSegment(out, s, flat);
    s.x1 += float(up * im.offset), s.y1 += float(up * im.H);
    addContactSegment(out, s, flat);
    SegmentInstance back = s;
    back.x0 -= float(up * im.offset), back.x1 -= float(up * im.offset);
    back.y0 -= float(up * im.H), back.y1 -= float(up * im.H);
    return addContactSegment(out, back, flat);
  }
  const double dx = s.x1 - s.x0, Lx = im.Lx;
  s.x1 = float(s.x0 + dx - Lx * std::round(dx / Lx));
  addWithImage(out, s, im);
}

void addArrow(std::vector<SegmentInstance>& out, double x, double y, double dx, double dy,
              float halfWidth, uint32_t rgba, const XImages& im) {
  const double len = std::hypot(dx, dy);
  if (!(len > 0)) return;
  const double ux = dx / len, uy = dy / len, head = 0.3 * len;
  const double tipX = x + dx, tipY = y + dy;
  auto stroke = [&](double x0, double y0, double x1, double y1) {
    addWithImage(out, {float(x0), float(y0), float(x1), float(y1), halfWidth, rgba}, im);
  };
  stroke(x, y, tipX, tipY);
  // Head strokes at +-30 degrees from the reversed direction.
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  stroke(tipX, tipY, tipX - head * (ux * c - uy * s), tipY - head * (uy * c + ux * s));
  stroke(tipX, tipY, tipX - head * (ux * c + uy * s), tipY - head * (uy * c - ux * s));
}

}  // namespace shearlab
