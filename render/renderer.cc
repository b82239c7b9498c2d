#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "disk_pass.h"
#include "gl_api.h"
#include "imgui.h"
#include "imgui_layer.h"
#include "info_overlay.h"
#include "legend.h"
#include "segment_pass.h"

namespace shearlab {
namespace {

constexpr float kMinHalfWidthPixels = 0.75f;  // thinner contacts would vanish
constexpr float kArrowHalfWidthPixels = 0.9f;
constexpr Rgba kBoxOutline = Rgba::hex(0xc8c8c8);

WorldToClip worldToClip(const FrameLayout& l) {
  const double ppu = l.pixelsPerUnit, W = l.width, H = l.height;
  const double boxBottom = H - l.box.y - l.box.h;  // GL rows count from the bottom
  WorldToClip v;
  v.scaleX = float(2 * ppu / W);
  v.scaleY = float(2 * ppu / H);
  v.offsetX = float(2 * (l.box.x - l.world.xMin * ppu) / W - 1);
  v.offsetY = float(2 * (boxBottom - l.world.yMin * ppu) / H - 1);
  v.unitsPerPixel = float(1 / ppu);
  return v;
}

void checkColors(const ColorMode& mode, const FrameColors& c, const Snapshot& s) {
  if (c.disk.size() != s.size())
    throw std::logic_error("colour mode '" + mode.name() + "' gave " +
                           std::to_string(c.disk.size()) + " disk colours for " +
                           std::to_string(s.size()) + " disks");
  if (!c.contact.empty() && c.contact.size() != s.contacts.size())
    throw std::logic_error("colour mode '" + mode.name() + "' gave " +
                           std::to_string(c.contact.size()) + " contact styles for " +
                           std::to_string(s.contacts.size()) + " contacts");
}

// Wall grains hidden by ViewOptions::walls.
bool hidden(const Snapshot& snap, const ViewOptions& view, size_t i) {
  return !view.walls && snap.kind.size() == snap.size() && snap.kind[i] != 0;
}

std::vector<DiskInstance> diskInstances(const Snapshot& snap, const FrameColors& colors,
                                        const ViewOptions& viewOptions, const XImages& images) {
  std::vector<DiskInstance> disks;
  disks.reserve(snap.size() + snap.size() / 8);
  const bool haveTheta = snap.theta.size() == snap.size();
  for (size_t i = 0; i < snap.size(); ++i) {
    if (colors.disk[i].a == 0 || hidden(snap, viewOptions, i)) continue;
    addDisk(disks,
            {float(snap.x[i]), float(snap.y[i]), float(snap.R[i]),
             float(haveTheta ? snap.theta[i] : 0.0), colors.disk[i].packed()},
            images);
  }
  return disks;
}

std::vector<SegmentInstance> contactSegments(const Snapshot& snap, const FrameColors& colors,
                                             const WorldToClip& view,
                                             const ViewOptions& viewOptions,
                                             const XImages& images) {
  std::vector<SegmentInstance> segments;
  if (!viewOptions.contacts) return segments;
  const float minHalf = kMinHalfWidthPixels * view.unitsPerPixel;
  for (size_t k = 0; k < colors.contact.size(); ++k) {
    const ContactStyle& style = colors.contact[k];
    const SnapshotContact& c = snap.contacts[k];
    if (!(style.width > 0) || style.color.a == 0) continue;
    if (c.i < 0 || c.j < 0 || size_t(c.i) >= snap.size() || size_t(c.j) >= snap.size()) continue;
    // A contact with a hidden wall grain would end in empty space.
    if (hidden(snap, viewOptions, size_t(c.i)) || hidden(snap, viewOptions, size_t(c.j))) continue;
    addContactSegment(
        segments,
        {float(snap.x[c.i]), float(snap.y[c.i]), float(snap.x[c.j]), float(snap.y[c.j]),
         std::max(float(0.5 * style.width), minHalf), style.color.packed()},
        images);
  }
  // Thick chains first, so the thin (often sliding) contacts stay visible on top.
  std::stable_sort(
      segments.begin(), segments.end(),
      [](const SegmentInstance& a, const SegmentInstance& b) { return a.halfWidth > b.halfWidth; });
  return segments;
}

std::vector<SegmentInstance> arrowSegments(const FrameColors& colors, const WorldToClip& view,
                                           const XImages& images) {
  std::vector<SegmentInstance> segments;
  for (const Arrow& a : colors.arrows)
    addArrow(segments, a.x, a.y, a.dx, a.dy, kArrowHalfWidthPixels * view.unitsPerPixel,
             a.color.packed(), images);
  return segments;
}

void clearViewport(const Viewport& vp, Rgba background) {
  glViewport(vp.x, vp.y, vp.width, vp.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, vp.y, vp.width, vp.height);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

// Where the scene may draw: the box, cut to x in [0, Lx] unless the images are shown.
PixelRect sceneClip(const FrameLayout& l) {
  PixelRect r = l.box;
  if (l.periodicImages) return r;
  const PixelRect c = l.cellPixels();
  const float left = std::max(r.x, c.x), right = std::min(r.x + r.w, c.x + c.w);
  if (left != r.x || right != r.x + r.w) r.x = left, r.w = std::max(0.0f, right - left);
  return r;
}

void scissorTo(const Viewport& vp, const PixelRect& b) {
  int left = int(std::floor(b.x)), right = int(std::ceil(b.x + b.w));
  int top = int(std::floor(b.y)), bottom = int(std::ceil(b.y + b.h));
  if (b.w <= 0 || b.h <= 0) right = left, bottom = top;  // nothing of the box is in view
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x + left, vp.y + (vp.height - bottom), right - left, bottom - top);
}

}  // namespace

void requireRendererContext() {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!version) throw std::runtime_error("no OpenGL context is current");
  int major = 0, minor = 0;
  std::sscanf(version, "%d.%d", &major, &minor);
  if (major * 10 + minor < 33)
    throw std::runtime_error(std::string("the renderer needs OpenGL 3.3, this context is ") +
                             version);
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  if (profile & GL_CONTEXT_CORE_PROFILE_BIT)
    throw std::runtime_error(
        std::string("the renderer needs a compatibility-profile context (its text uses ImGui's "
                    "OpenGL2 backend), this one is core: ") +
        version);
}

Renderer::Renderer(const std::string& fontPath) {
  requireRendererContext();
  disks_ = std::make_unique<DiskPass>();
  segments_ = std::make_unique<SegmentPass>();
  text_ = std::make_unique<ImGuiLayer>(fontPath);
}

Renderer::~Renderer() = default;

Glyphs Renderer::glyphs() const {
  return text_->glyphs();
}

FrameLayout Renderer::layoutFor(const Snapshot& snap, const RenderOptions& options,
                                const Viewport& vp) {
  return layoutFrame(vp.width, vp.height, snapshotBounds(snap), options.header, options.legend,
                     options.view);
}

void Renderer::draw(const Snapshot& snap, const ColorMode& mode, const RenderOptions& options,
                    const Viewport& vp) {
  if (vp.width <= 0 || vp.height <= 0) return;
  const FrameLayout layout = layoutFor(snap, options, vp);
  ColorModeOptions modeOptions = options.mode;
  modeOptions.glyphs = text_->glyphs();
  const FrameColors colors = mode.colorize(snap, modeOptions);
  checkColors(mode, colors, snap);
  const WorldToClip view = worldToClip(layout);
  // The period is the box's width, not the (zoomed or widened) world's.
  const double Lx = layout.cell.xMax - layout.cell.xMin;
  XImages images = layout.periodicImages
                       ? XImages::covering(Lx, layout.world.xMin, layout.world.xMax)
                       : XImages(Lx);
  if (snap.leesEdwards)
    images = images.sheared(snap.yBottom, snap.yTop - snap.yBottom, snap.topShift);
  const ViewOptions& v = options.view;
  const std::vector<DiskInstance> disks = diskInstances(snap, colors, v, images);
  const std::vector<SegmentInstance> contacts = contactSegments(snap, colors, view, v, images);
  const std::vector<SegmentInstance> arrows = arrowSegments(colors, view, images);

  clearViewport(vp, options.background);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);  // frames stay opaque under blending
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  scissorTo(vp, sceneClip(layout));  // without images, they are cut at the seam
  disks_->draw(disks, view, v.rotationMarks);
  segments_->draw(contacts, view);
  segments_->draw(arrows, view);
  glDisable(GL_SCISSOR_TEST);
  drawText(snap, colors.legend, layout, vp);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void Renderer::drawText(const Snapshot& snap, const Legend& legend, const FrameLayout& layout,
                        const Viewport& vp) {
  const int fbW = vp.framebufferWidth > 0 ? vp.framebufferWidth : vp.x + vp.width;
  const int fbH = vp.framebufferHeight > 0 ? vp.framebufferHeight : vp.y + vp.height;
  const float ox = float(vp.x), oy = float(fbH - (vp.y + vp.height));  // top-left, y down
  const std::vector<std::string> header =
      layout.showHeader ? overlayLines(snap, text_->glyphs()) : std::vector<std::string>{};
  text_->frame(fbW, fbH, layout.fontPixels, [&](ImDrawList& dl, ImFont& font) {
    dl.PushClipRect(ImVec2(ox, oy), ImVec2(ox + vp.width, oy + vp.height));
    // The outline marks [0, Lx] however the view is zoomed, cut a little outside the box.
    const PixelRect& a = layout.box;
    const PixelRect b = layout.cellPixels();
    dl.PushClipRect(ImVec2(ox + a.x - 3, oy + a.y - 3),
                    ImVec2(ox + a.x + a.w + 3, oy + a.y + a.h + 3), true);
    dl.AddRect(ImVec2(ox + b.x - 1, oy + b.y - 1), ImVec2(ox + b.x + b.w + 1, oy + b.y + b.h + 1),
               IM_COL32(kBoxOutline.r, kBoxOutline.g, kBoxOutline.b, 255));
    dl.PopClipRect();
    if (layout.showHeader) drawOverlay(dl, font, header, layout, ox, oy);
    if (layout.showLegend) drawLegend(dl, font, legend, layout, ox, oy);
    dl.PopClipRect();
  });
}

}  // namespace shearlab
