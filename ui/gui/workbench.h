// The workbench window: the renderer's picture of the latest snapshot in the main view, the
// panels on the right, live plots below; mouse zoom, pan and picking in the view. It reads the
// engine thread's snapshots and status and talks to it only through commands.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "glfw_window.h"
#include "gui_script.h"
#include "live_plots.h"
#include "panels.h"
#include "render/fonts.h"
#include "view_cache.h"
#include "view_state.h"
#include "window_recorder.h"

struct ImGuiContext;

namespace shearlab {

class Renderer;
class ColorMode;

class Workbench : public ScriptTarget {
 public:
  Workbench(GlfwWindow& window, EngineThread& engine, std::string presetDir);
  ~Workbench() override;
  Workbench(const Workbench&) = delete;
  Workbench& operator=(const Workbench&) = delete;

  void pollEvents();  // window events go to the workbench's ImGui context
  void frame();       // draws and shows one frame
  double frameSeconds() const { return frameSeconds_; }
  int64_t viewRedraws() const { return cache_->redraws(); }

  // ScriptTarget
  void setColorMode(const std::string& mode) override;
  void requestScreenshot(const std::string& path) override { screenshotPath_ = path; }
  bool screenshotPending() const override { return !screenshotPath_.empty(); }
  void setZoom(double zoom) override;
  void show(const std::string& what, bool on) override;
  void select(int disk) override { view_.selected = disk; }
  void record(bool start) override;
  void close() override { window_.requestClose(); }
  const std::string& lastScreenshotError() const { return screenshotError_; }

 private:
  struct Areas {
    int width = 0, height = 0;  // framebuffer
    Viewport view;              // the main view (GL coordinates)
    float sideX = 0, plotsY = 0;
  };
  Areas areas() const;
  void handleViewMouse(const Snapshot& snap, const Viewport& vp);
  void drawPanels(const Areas& a, const Snapshot& snap, const EngineStatus& st);
  void afterDrawing(const Areas& a, const Snapshot& snap);
  std::string viewKey(const Snapshot& snap) const;

  GlfwWindow& window_;
  EngineThread& engine_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<ColorMode> mode_;
  std::unique_ptr<ViewCache> cache_ = std::make_unique<ViewCache>();
  std::string modeName_;
  ImGuiContext* gui_ = nullptr;
  ViewState view_;
  LivePlots plots_;
  Glyphs glyphs_ = Glyphs::Ascii;  // what the panels' font can draw
  WindowRecorder recorder_;
  std::vector<PresetEntry> presets_;
  int stepsPerFrame_ = 0;
  std::string branchFolder_, presetSavePath_ = "my-scene.json";
  int branchGeneration_ = -1;
  std::string screenshotPath_, screenshotError_;
  uint64_t lastRecorded_ = 0;
  bool dragging_ = false, pointerMoved_ = false;
  double frameSeconds_ = 0, lastFrameAt_ = 0, nextRedrawAt_ = 0;
};

}  // namespace shearlab
