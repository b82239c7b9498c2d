// A GLFW window with a compatibility-profile OpenGL context (the renderer's text uses ImGui's
// OpenGL2 backend), as a GlContext the renderer can draw into.
#pragma once
#include <stdexcept>
#include <string>

#include "render/gl_context.h"

struct GLFWwindow;

namespace shearlab {

// No display, or no GL context could be made: the message says what to do instead.
struct WindowUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "" when a window can be opened here (a display is named); else why not, with the headless way.
std::string windowUnavailableReason();

class GlfwWindow : public GlContext {
 public:
  GlfwWindow(int width, int height, const std::string& title);  // throws WindowUnavailable
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  void makeCurrent() override;
  int width() const override;  // framebuffer pixels
  int height() const override;
  void present() override;
  std::string description() const override;

  bool shouldClose() const;
  void requestClose();
  void pollEvents();
  GLFWwindow* handle() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace shearlab
