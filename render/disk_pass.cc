#include "disk_pass.h"

#include <cstddef>

namespace shearlab {
namespace {

const char kVertex[] = R"(#version 330 core
layout(location = 0) in vec2 aCorner;  // a triangle around the unit circle
layout(location = 1) in vec4 aDisk;    // x, y, radius, theta
layout(location = 2) in vec4 aColor;
uniform vec2 uScale, uOffset;
uniform float uPixel;  // length units per pixel
out vec2 vLocal;       // position relative to the centre, length units
flat out vec4 vColor;
flat out float vRadius;
flat out vec2 vDirection;  // of the rotation tick; trigonometry once per disk, not per pixel
void main() {
  vLocal = aCorner * (aDisk.z + uPixel);  // one pixel of margin for the antialiased rim
  gl_Position = vec4((aDisk.xy + vLocal) * uScale + uOffset, 0.0, 1.0);
  vColor = aColor;
  vRadius = aDisk.z;
  vDirection = vec2(cos(aDisk.w), sin(aDisk.w));
}
)";

const char kFragment[] = R"(#version 330 core
in vec2 vLocal;
flat in vec4 vColor;
flat in float vRadius;
flat in vec2 vDirection;
uniform float uPixel;
uniform float uMarks;  // 1: draw the rotation tick, 0: a plain disk
out vec4 fragColor;
float coverage(float insideBy) { return clamp(insideBy / uPixel + 0.5, 0.0, 1.0); }
void main() {
  float R = vRadius, r = length(vLocal);  // the corners of the triangle are discarded
  float disk = coverage(R - r);
  if (disk <= 0.0) discard;
  vec3 fill = vColor.rgb;
  // Outline: 6% of R, between half a pixel and 1.5 pixels, darker than the fill.
  float outlineWidth = clamp(0.06 * R / uPixel, 0.5, 1.5) * uPixel;
  float outline = coverage(r - (R - outlineWidth));
  // Tick from 0.35 R to 0.9 R along theta; the centre keeps the fill colour.
  float along = dot(vLocal, vDirection);
  float across = abs(dot(vLocal, vec2(-vDirection.y, vDirection.x)));
  float halfWidth = max(0.08 * R, 0.6 * uPixel);
  float tick = uMarks * coverage(halfWidth - across) * coverage(along - 0.35 * R) * coverage(0.9 * R - along);
  float luminance = dot(fill, vec3(0.2126, 0.7152, 0.0722));
  vec3 ink = luminance > 0.45 ? fill * 0.3 : mix(fill, vec3(1.0), 0.75);
  vec3 c = mix(fill, ink, tick);
  c = mix(c, fill * 0.45, outline);
  fragColor = vec4(c, vColor.a * disk);
}
)";

// One triangle per disk, not a quad: llvmpipe's cost at 20,000 disks is per triangle (set-up
// and binning), and an equilateral triangle around the circle is a third faster overall.
const float kCorners[] = {0, 2, -1.7320508f, -1, 1.7320508f, -1};

}  // namespace

DiskPass::DiskPass()
    : program_("disk", kVertex, kFragment),
      view_(program_),
      marks_(program_.uniform("uMarks")),
      batch_(kCorners) {
  batch_.attribute(1, 4, GL_FLOAT, GL_FALSE, offsetof(DiskInstance, x));
  batch_.attribute(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(DiskInstance, rgba));
}

void DiskPass::draw(const std::vector<DiskInstance>& disks, const WorldToClip& view,
                    bool rotationMarks) {
  if (disks.empty()) return;
  glUseProgram(program_.id());
  view_.set(view);
  glUniform1f(marks_, rotationMarks ? 1.0f : 0.0f);
  batch_.draw(disks);
  glUseProgram(0);
}

}  // namespace shearlab
