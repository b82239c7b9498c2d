#include "imgui_layer.h"

#include <stdexcept>
#include <utility>

#include "backends/imgui_impl_opengl2.h"
#include "gl_api.h"
#include "imgui.h"

namespace shearlab {
namespace {

// Restores the ImGui context that was current before (another layer's, or none).
class ScopedImGuiContext {
 public:
  explicit ScopedImGuiContext(ImGuiContext* c) : previous_(ImGui::GetCurrentContext()) {
    ImGui::SetCurrentContext(c);
  }
  ~ScopedImGuiContext() { ImGui::SetCurrentContext(previous_); }

 private:
  ImGuiContext* previous_;
};

}  // namespace

std::mutex& imguiMutex() {
  static std::mutex m;
  return m;
}

ImGuiLayer::ImGuiLayer(std::string fontPath)
    : fontPath_(std::move(fontPath)),
      glyphs_(trueTypeFontUsable(fontPath_) ? Glyphs::Unicode : Glyphs::Ascii) {
  std::lock_guard<std::mutex> lock(imguiMutex());
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini next to the frames
  io.LogFilename = nullptr;
  const bool ok = ImGui_ImplOpenGL2_Init();
  ImGui::SetCurrentContext(previous);
  if (!ok) {
    ImGui::DestroyContext(context_);
    throw std::runtime_error("cannot initialise Dear ImGui's OpenGL2 backend");
  }
}

ImGuiLayer::~ImGuiLayer() {
  std::lock_guard<std::mutex> lock(imguiMutex());
  ScopedImGuiContext scope(context_);
  ImGui_ImplOpenGL2_Shutdown();
  ImGui::SetCurrentContext(nullptr);
  ImGui::DestroyContext(context_);
}

void ImGuiLayer::useFontSize(float fontPixels) {
  if (font_ && fontPixels == fontPixels_) return;
  ImGuiIO& io = ImGui::GetIO();
  if (font_) ImGui_ImplOpenGL2_DestroyFontsTexture();
  io.Fonts->Clear();
  font_ = addShearlabFont(*io.Fonts, fontPixels, &glyphs_, fontPath_);
  fontPixels_ = fontPixels;
  ImGui_ImplOpenGL2_CreateFontsTexture();
}

void ImGuiLayer::frame(int framebufferWidth, int framebufferHeight, float fontPixels,
                       const std::function<void(ImDrawList&, ImFont&)>& draw) {
  std::lock_guard<std::mutex> lock(imguiMutex());
  ScopedImGuiContext scope(context_);
  useFontSize(fontPixels);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(framebufferWidth), float(framebufferHeight));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = 1.0f / 60.0f;
  ImGui_ImplOpenGL2_NewFrame();
  ImGui::NewFrame();
  draw(*ImGui::GetForegroundDrawList(), *font_);
  ImGui::Render();
  // The backend draws from client-side arrays: nothing of ours may stay bound.
  glUseProgram(0);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace shearlab
