// Draws one Snapshot into whatever OpenGL context is current, inside a given viewport: disks in
// one draw call (periodic images across x = 0 / Lx), contacts and arrows as batches of
// segments, then the text header and the colour mode's legend through ImGui. It never creates
// a window or a context (see gl_context.h).
#pragma once
#include <memory>
#include <string>

#include "color_mode.h"
#include "scene_layout.h"

namespace shearlab {

class DiskPass;
class SegmentPass;
class ImGuiLayer;

struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;  // GL window coordinates: origin bottom-left
  // Size of the whole framebuffer (the text layer needs it); 0 = the viewport's own size.
  int framebufferWidth = 0, framebufferHeight = 0;
};

struct RenderOptions {
  ColorModeOptions mode;
  bool header = true;  // scene, strain, mu, phi, J, chi
  bool legend = true;
  Rgba background = Rgba::hex(0xffffff);
  ViewOptions view;  // zoom, pan, periodic images, what to leave out (scene_layout.h)
};

class Renderer {
 public:
  // Needs a current OpenGL >= 3.3 compatibility-profile context (ImGui's OpenGL2 backend draws
  // the text); throws std::runtime_error naming what is missing. The text font is the
  // TrueType font at `fontPath` (fonts.h), or ImGui's ASCII font when that cannot be loaded.
  explicit Renderer(const std::string& fontPath = shearlabFontPath());
  ~Renderer();  // with the same context current
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The legend and header write their symbols for the text font (options.mode.glyphs is
  // replaced by glyphs()).
  void draw(const Snapshot& snap, const ColorMode& mode, const RenderOptions& options,
            const Viewport& viewport);
  // Unicode when the TrueType font was found (fonts.h), else Ascii: mu, phi, ... by name.
  Glyphs glyphs() const;

  // Where draw() puts things (viewport pixels, origin top-left): for tests and picking
  // (FrameLayout::toWorld, pickDisk in scene_layout.h).
  static FrameLayout layoutFor(const Snapshot& snap, const RenderOptions& options,
                               const Viewport& viewport);

 private:
  void drawText(const Snapshot& snap, const Legend& legend, const FrameLayout& layout,
                const Viewport& viewport);
  std::unique_ptr<DiskPass> disks_;
  std::unique_ptr<SegmentPass> segments_;
  std::unique_ptr<ImGuiLayer> text_;
};

// Checks the current context can run the renderer; throws std::runtime_error if not.
void requireRendererContext();

}  // namespace shearlab
