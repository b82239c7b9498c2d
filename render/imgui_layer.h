// Text and legends through Dear ImGui's OpenGL2 backend, drawn into the current GL context
// (ImGui's OpenGL3 backend cannot load its GL functions under OSMesa). There is no platform
// window: display size and time step are set by hand each frame.
//
// This ImGui build keeps its current context in a process-wide global, so every frame holds
// imguiMutex() from NewFrame to RenderDrawData; code that uses ImGui elsewhere in the process
// (a GUI) must hold it too.
#pragma once
#include <functional>
#include <mutex>
#include <string>

#include "fonts.h"

struct ImGuiContext;
struct ImDrawList;
struct ImFont;

namespace shearlab {

std::mutex& imguiMutex();

class ImGuiLayer {
 public:
  // Needs a current GL compatibility-profile context. The font is the TrueType font of
  // `fontPath` (fonts.h), or ImGui's built-in one when that cannot be loaded.
  explicit ImGuiLayer(std::string fontPath = shearlabFontPath());
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // One ImGui frame over a framebuffer of the given size; `draw` adds to the foreground draw
  // list with the font at `fontPixels` (the atlas is rebuilt when the size changes).
  void frame(int framebufferWidth, int framebufferHeight, float fontPixels,
             const std::function<void(ImDrawList&, ImFont&)>& draw);
  // What the font draws: how text for this layer writes its symbols (fonts.h).
  Glyphs glyphs() const { return glyphs_; }

 private:
  void useFontSize(float fontPixels);
  std::string fontPath_;
  Glyphs glyphs_ = Glyphs::Ascii;
  ImGuiContext* context_ = nullptr;
  ImFont* font_ = nullptr;
  float fontPixels_ = 0;
};

}  // namespace shearlab
