#include "glfw_window.h"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace shearlab {
namespace {

std::string lastGlfwError() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text ? text : "unknown GLFW error";
}

bool haveXvfbRun() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

std::string headlessAdvice() {
  std::string m = "shearlab run PRESET --frames writes the same pictures headless";
  if (haveXvfbRun()) m += ", or start the window under a virtual display: xvfb-run -a shearlab gui";
  return m;
}

}  // namespace

std::string windowUnavailableReason() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x && *x) || (wayland && *wayland)) return "";
  return "no display (DISPLAY is not set): " + headlessAdvice();
}

GlfwWindow::GlfwWindow(int width, int height, const std::string& title) {
  if (const std::string why = windowUnavailableReason(); !why.empty()) throw WindowUnavailable(why);
  if (!glfwInit())
    throw WindowUnavailable("cannot open the display (" + lastGlfwError() +
                            "): " + headlessAdvice());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_COMPAT_PROFILE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = lastGlfwError();
    glfwTerminate();
    throw WindowUnavailable("cannot create an OpenGL 3.3 compatibility window (" + why +
                            "): " + headlessAdvice());
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // the engine's rate is not tied to the monitor's
}

GlfwWindow::~GlfwWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::makeCurrent() {
  glfwMakeContextCurrent(window_);
}

int GlfwWindow::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int GlfwWindow::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

void GlfwWindow::present() {
  glfwSwapBuffers(window_);
}

std::string GlfwWindow::description() const {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " on " + (renderer ? renderer : "?");
}

bool GlfwWindow::shouldClose() const {
  return glfwWindowShouldClose(window_);
}

void GlfwWindow::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}

void GlfwWindow::pollEvents() {
  glfwPollEvents();
}

}  // namespace shearlab
