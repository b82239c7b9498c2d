#include "segment_pass.h"

#include <cstddef>

namespace shearlab {
namespace {

const char kVertex[] = R"(#version 330 core
layout(location = 0) in vec2 aCorner;  // x along (1 = second end), y across (1 = half width)
layout(location = 1) in vec4 aEnds;    // x0, y0, x1, y1
layout(location = 2) in float aHalfWidth;
layout(location = 3) in vec4 aColor;
uniform vec2 uScale, uOffset;
uniform float uPixel;
out float vAlong;   // from the first end, length units
out float vAcross;  // signed distance from the centre line, length units
flat out float vLength;
flat out float vHalfWidth;
flat out vec4 vColor;
void main() {
  vec2 d = aEnds.zw - aEnds.xy;
  float len = length(d);
  vec2 t = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vAlong = aCorner.x * len;
  vAcross = aCorner.y * (aHalfWidth + uPixel);
  vec2 p = aEnds.xy + t * vAlong + vec2(-t.y, t.x) * vAcross;
  gl_Position = vec4(p * uScale + uOffset, 0.0, 1.0);
  vLength = len;
  vHalfWidth = aHalfWidth;
  vColor = aColor;
}
)";

const char kFragment[] = R"(#version 330 core
in float vAlong;
in float vAcross;
flat in float vLength;
flat in float vHalfWidth;
flat in vec4 vColor;
uniform float uPixel;
out vec4 fragColor;
void main() {
  float inside = clamp((vHalfWidth - abs(vAcross)) / uPixel + 0.5, 0.0, 1.0);
  if (inside <= 0.0 || vAlong > vLength) discard;  // the triangle's spare corner
  fragColor = vec4(vColor.rgb, vColor.a * inside);
}
)";

// One triangle holding the segment's rectangle (as DiskPass, triangles are what llvmpipe pays
// for): (0, -1), (2, -1), (0, 3) contains [0, 1] x [-1, 1].
const float kCorners[] = {0, -1, 2, -1, 0, 3};

}  // namespace

SegmentPass::SegmentPass()
    : program_("segment", kVertex, kFragment), view_(program_), batch_(kCorners) {
  batch_.attribute(1, 4, GL_FLOAT, GL_FALSE, offsetof(SegmentInstance, x0));
  batch_.attribute(2, 1, GL_FLOAT, GL_FALSE, offsetof(SegmentInstance, halfWidth));
  batch_.attribute(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(SegmentInstance, rgba));
}

void SegmentPass::draw(const std::vector<SegmentInstance>& segments, const WorldToClip& view) {
  if (segments.empty()) return;
  glUseProgram(program_.id());
  view_.set(view);
  batch_.draw(segments);
  glUseProgram(0);
}

}  // namespace shearlab
