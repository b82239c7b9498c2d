#include "workbench.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "backends/imgui_impl_glfw.h"
#include "backends/imgui_impl_opengl3.h"
#include "engine/run/wall_clock.h"
#include "render/color_mode_registry.h"
#include "render/fonts.h"
#include "render/gl_api.h"
#include "render/imgui_layer.h"
#include "render/png_io.h"
#include "render/read_pixels.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

// Holds the process-wide ImGui lock with the workbench's context current.
class GuiScope {
 public:
  explicit GuiScope(ImGuiContext* c) : lock_(imguiMutex()) { ImGui::SetCurrentContext(c); }

 private:
  std::lock_guard<std::mutex> lock_;
};

// A free folder next to `folder` for a branch: FOLDER-branch, FOLDER-branch-2, ...
std::string freeBranchFolder(const std::string& folder) {
  for (int k = 1;; ++k) {
    const std::string dir = folder + "-branch" + (k == 1 ? "" : "-" + std::to_string(k));
    if (!fs::exists(dir + "/observables.jsonl")) return dir;
  }
}

}  // namespace

Workbench::Workbench(GlfwWindow& window, EngineThread& engine, std::string presetDir)
    : window_(window), engine_(engine), presets_(findPresets(presetDir)) {
  window_.makeCurrent();
  renderer_ = std::make_unique<Renderer>();
  setColorMode(view_.colorMode);
  GuiScope scope(nullptr);
  gui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(gui_);
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
  ImGui::StyleColorsLight();
  addShearlabFont(*ImGui::GetIO().Fonts, 14.0f, &glyphs_);  // Greek if DejaVu Sans is there
  ImGui_ImplGlfw_InitForOpenGL(window_.handle(), true);
  ImGui_ImplOpenGL3_Init("#version 130");
  engine_.setSnapshotInterval(1.0 / 30);
}

Workbench::~Workbench() {
  recorder_.stop();
  window_.makeCurrent();
  cache_.reset();
  {
    GuiScope scope(gui_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext(gui_);
    ImGui::SetCurrentContext(nullptr);
  }
  renderer_.reset();
}

void Workbench::setColorMode(const std::string& mode) {
  std::unique_ptr<ColorMode> m;
  try {
    m = makeColorMode(mode);
  } catch (const std::exception& e) {
    throw RunInputError(e.what());
  }
  if (!m) throw RunInputError("unknown colour mode '" + mode + "'");
  mode_ = std::move(m);
  modeName_ = view_.colorMode = mode;
}

void Workbench::setZoom(double zoom) {
  view_.view.zoom = std::max(1.0, zoom);
}

void Workbench::show(const std::string& what, bool on) {
  if (what == "contacts") view_.view.contacts = on;
  if (what == "marks") view_.view.rotationMarks = on;
  if (what == "walls") view_.view.walls = on;
  if (what == "images") view_.view.periodicImages = on;
}

void Workbench::record(bool start) {
  if (start)
    recorder_.start(engine_.status().folder + "/window-frames");
  else
    recorder_.stop();
}

void Workbench::pollEvents() {
  GuiScope scope(gui_);
  window_.pollEvents();
}

Workbench::Areas Workbench::areas() const {
  Areas a;
  a.width = window_.width();
  a.height = window_.height();
  const int side = std::min(460, std::max(300, a.width * 3 / 10));
  const int plots = std::clamp(a.height / 4, 140, 260);
  a.sideX = float(a.width - side);
  a.plotsY = float(a.height - plots);
  a.view = Viewport{0, plots, a.width - side, a.height - plots, a.width, a.height};
  return a;
}

// Wheel: zoom about the pointer; drag: pan; click: select the disk under the pointer.
void Workbench::handleViewMouse(const Snapshot& snap, const Viewport& vp) {
  ImGuiIO& io = ImGui::GetIO();
  const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
  const float px = io.MousePos.x * sx, py = io.MousePos.y * sy;  // the view starts at the top
  const RenderOptions options = view_.renderOptions();
  const FrameLayout layout = Renderer::layoutFor(snap, options, vp);
  const bool inside = !io.WantCaptureMouse && layout.box.contains(px, py);
  ViewOptions& v = view_.view;
  auto centre = [&](const FrameLayout& l) {
    return l.toWorld(l.box.x + l.box.w / 2, l.box.y + l.box.h / 2);
  };
  if (inside && io.MouseWheel != 0) {
    const WorldPoint under = layout.toWorld(px, py), c = centre(layout);
    v.centerX = c.x;
    v.centerY = c.y;
    v.zoom = std::clamp(v.zoom * std::pow(1.2, io.MouseWheel), 1.0, 1000.0);
    const FrameLayout zoomed = Renderer::layoutFor(snap, view_.renderOptions(), vp);
    const WorldPoint moved = zoomed.toWorld(px, py);
    v.centerX += under.x - moved.x;
    v.centerY += under.y - moved.y;
  }
  if (inside && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) dragging_ = true;
  if (dragging_ && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3.0f)) {
    const WorldPoint c = centre(layout);
    v.centerX = c.x - io.MouseDelta.x * sx / layout.pixelsPerUnit;
    v.centerY = c.y + io.MouseDelta.y * sy / layout.pixelsPerUnit;
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    const bool click = dragging_ && ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 3.0f).x == 0 &&
                       ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 3.0f).y == 0;
    if (click && inside) view_.selected = pickDisk(snap, layout, px, py);
    dragging_ = false;
  }
  if (view_.selected >= 0 && static_cast<size_t>(view_.selected) < snap.size()) {
    const int i = view_.selected;  // a ring around the inspected disk
    const ImVec2 at(layout.toPixelX(snap.x[i]) / sx, layout.toPixelY(snap.y[i]) / sy);
    ImGui::GetForegroundDrawList()->AddCircle(at, float(snap.R[i] * layout.pixelsPerUnit / sx) + 2,
                                              IM_COL32(220, 0, 120, 255), 0, 2.5f);
  }
  // Hover tips once the pointer has moved: a virtual display's pointer rests mid-window.
  if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) pointerMoved_ = true;
  if (inside && !dragging_ && pointerMoved_) {
    const int hover = pickDisk(snap, layout, px, py);
    if (hover >= 0)
      ImGui::SetTooltip("disk %d  R %.3g  V (%.3g, %.3g)  omega %.3g\nclick to inspect", hover,
                        snap.R[hover], snap.vx[hover], snap.vy[hover], snap.w[hover]);
  }
}

void Workbench::drawPanels(const Areas& a, const Snapshot& snap, const EngineStatus& st) {
  if (st.runGeneration != branchGeneration_) {
    branchFolder_ = freeBranchFolder(st.folder);
    branchGeneration_ = st.runGeneration;
  }
  PanelContext c{engine_,         st,       snap,           view_,
                 recorder_,       presets_, stepsPerFrame_, branchFolder_,
                 presetSavePath_, glyphs_};
  const ImGuiWindowFlags fixed =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  ImGui::SetNextWindowPos(ImVec2(a.sideX, 0));
  ImGui::SetNextWindowSize(ImVec2(a.width - a.sideX, float(a.height)));
  ImGui::Begin("shearlab workbench", nullptr, fixed);
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("run")) drawRunPanel(c);
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("parameters")) drawParametersPanel(c);
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::CollapsingHeader("view")) drawViewPanel(c);
  if (ImGui::CollapsingHeader("inspect") || view_.selected >= 0) drawInspectPanel(c);
  if (ImGui::CollapsingHeader("scenes")) drawScenesPanel(c);
  if (ImGui::CollapsingHeader("record")) drawRecordPanel(c);
  ImGui::Text("%.0f frames/s", frameSeconds_ > 0 ? 1 / frameSeconds_ : 0.0);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(0, a.plotsY));
  ImGui::SetNextWindowSize(ImVec2(a.sideX, a.height - a.plotsY));
  ImGui::Begin("live plots", nullptr, fixed | ImGuiWindowFlags_NoTitleBar);
  const auto& steady = plots_.steady();
  if (steady && steady->reached) {
    const auto mu = steady->values.at("mu"), phi = steady->values.at("phi");
    ImGui::Text(
        "steady since strain %.2f (judged from %.2f): mu = %.4f +- %.4f, phi = %.4f +- %.4f",
        steady->startStrain, plots_.judgedFrom(), mu.mean, mu.error, phi.mean, phi.error);
  } else if (steady) {
    ImGui::TextDisabled("not steady yet (judged from strain %.2f): %s", plots_.judgedFrom(),
                        steady->reasons.empty() ? "" : steady->reasons.front().c_str());
  } else {
    ImGui::TextDisabled("not steady yet: too few samples since strain %.2f", plots_.judgedFrom());
  }
  const ImVec2 room = ImGui::GetContentRegionAvail();
  plots_.draw(room.x, room.y, glyphs_);
  ImGui::End();
}

// Screenshots (the whole window) and recorded frames (the view) read the finished picture.
void Workbench::afterDrawing(const Areas& a, const Snapshot& snap) {
  if (!screenshotPath_.empty()) {
    try {
      writePng(screenshotPath_, readPixels(0, 0, a.width, a.height));
      screenshotError_.clear();
    } catch (const std::exception& e) {
      screenshotError_ = e.what();
    }
    screenshotPath_.clear();
  }
  if (recorder_.recording() && snap.checksum != lastRecorded_) {
    lastRecorded_ = snap.checksum;
    const Viewport& v = a.view;
    recorder_.submit(readPixels(v.x, v.y, v.width, v.height),
                     {{"step", snap.step},
                      {"strain", snap.strain},
                      {"phase", phaseName(snap.phase)},
                      {"color", view_.colorMode},
                      {"zoom", view_.view.zoom},
                      {"mu_p", snap.mu_p},
                      {"mu", snap.latest ? snap.latest->mu : NAN}});
  }
}

// Everything the main view's picture depends on.
std::string Workbench::viewKey(const Snapshot& snap) const {
  const ViewOptions& v = view_.view;
  char key[256];
  std::snprintf(key, sizeof key, "%llx %s %d %.17g %.17g %.17g %.17g %d%d%d%d",
                static_cast<unsigned long long>(snap.checksum), view_.colorMode.c_str(),
                int(view_.mode.arrows), view_.mode.range, v.zoom, v.centerX, v.centerY,
                int(v.periodicImages), int(v.contacts), int(v.rotationMarks), int(v.walls));
  return key;
}

void Workbench::frame() {
  const double now = nowSeconds();
  if (lastFrameAt_ > 0) frameSeconds_ = 0.9 * frameSeconds_ + 0.1 * (now - lastFrameAt_);
  lastFrameAt_ = now;
  const auto snap = engine_.latest();
  const EngineStatus st = engine_.status();
  plots_.update(st, now);
  if (stepsPerFrame_ > 0 && engine_.idle())
    sendSimple(engine_, EngineCommand::Kind::Step, stepsPerFrame_);
  if (view_.colorMode != modeName_) setColorMode(view_.colorMode);
  const Areas a = areas();
  window_.makeCurrent();
  {
    GuiScope scope(gui_);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleViewMouse(*snap, a.view);
    drawPanels(a, *snap, st);
    ImGui::Render();
  }
  const RenderOptions options = view_.renderOptions();
  // A redraw at most every `cost` after the last one: drawing never takes more than half the
  // window's time, so panels and the mouse stay responsive on a software GL at 20,000 disks.
  // A screenshot waits for no throttle: it shows what the settings show now (a script's
  // `color` then `screenshot` caught the previous mode under load).
  const bool current = !screenshotPath_.empty();
  if ((now >= nextRedrawAt_ || current) &&
      cache_->begin(viewKey(*snap), a.view.width, a.view.height)) {
    renderer_->draw(*snap, *mode_, options,
                    Viewport{0, 0, a.view.width, a.view.height, a.view.width, a.view.height});
    glFinish();  // what it cost, not what was queued
    cache_->finish();
    const double end = nowSeconds();
    nextRedrawAt_ = end + (end - now);
  }
  glViewport(0, 0, a.width, a.height);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.94f, 0.94f, 0.94f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  cache_->show(a.view.x, a.view.y);
  {
    GuiScope scope(gui_);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  afterDrawing(a, *snap);
  window_.present();
}

}  // namespace shearlab
