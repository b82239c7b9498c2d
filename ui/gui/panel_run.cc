// Run control: pause / resume, single steps, speed, reset, checkpoint, rewind and branch, and
// what the engine last said.
#include <imgui.h>

#include <cstdio>

#include "panels.h"

namespace shearlab {

void sendSimple(EngineThread& engine, EngineCommand::Kind kind, int64_t steps) {
  EngineCommand c;
  c.kind = kind;
  c.steps = steps;
  engine.send(std::move(c));
}

namespace {

using K = EngineCommand::Kind;
const ImVec4 kRed(0.8f, 0.1f, 0.1f, 1), kGrey(0.4f, 0.4f, 0.4f, 1);

void drawRewind(PanelContext& c) {
  static int keep = 10;
  static double every = 0.5;
  ImGui::TextUnformatted("rewind points (in memory)");
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5);
  ImGui::InputInt("kept##keep", &keep);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5);
  ImGui::InputDouble("strain apart", &every, 0, 0, "%.3g");
  ImGui::SameLine();
  if (ImGui::Button("apply##keep") && keep >= 0 && every > 0) {
    EngineCommand k;
    k.kind = K::KeepRewind;
    k.steps = keep;
    k.value = every;
    c.engine.send(k);
  }
  const auto& points = c.status.rewindPoints;
  if (points.empty()) ImGui::TextColored(kGrey, "none yet (kept from strain 0 of the shear)");
  for (size_t i = points.size(); i-- > 0;) {
    const int k = static_cast<int>(points.size() - i);
    char label[96];
    std::snprintf(label, sizeof label, "strain %.3f (step %lld)##rw%zu", points[i].strain,
                  static_cast<long long>(points[i].step), i);
    if (ImGui::SmallButton(label)) sendSimple(c.engine, K::Rewind, k);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("rewind %d: back to this state", k);
  }
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 5);
  char folder[512];
  std::snprintf(folder, sizeof folder, "%s", c.branchFolder.c_str());
  if (ImGui::InputText("##branch", folder, sizeof folder)) c.branchFolder = folder;
  ImGui::SameLine();
  if (ImGui::Button("branch")) {
    EngineCommand b;
    b.kind = K::Branch;
    b.path = c.branchFolder;
    c.engine.send(b);
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("continue from here in a new run folder; its log's header names this run");
}

}  // namespace

void drawRunPanel(PanelContext& c) {
  const EngineStatus& st = c.status;
  const bool running = !st.paused || c.stepsPerFrame > 0;
  if (ImGui::Button(running ? "pause" : "resume", ImVec2(ImGui::GetFontSize() * 5, 0))) {
    if (running) {
      c.stepsPerFrame = 0;
      sendSimple(c.engine, K::Pause);
    } else {
      c.stepsPerFrame = 0;
      sendSimple(c.engine, K::Resume);
    }
  }
  ImGui::SameLine();
  static int stepCount = 1;
  if (ImGui::Button("step")) {
    c.stepsPerFrame = 0;
    sendSimple(c.engine, K::Pause);
    sendSimple(c.engine, K::Step, stepCount);
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5);
  ImGui::InputInt("##stepcount", &stepCount);
  if (stepCount < 1) stepCount = 1;
  ImGui::SameLine();
  if (ImGui::Button("reset")) sendSimple(c.engine, K::Reset);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("a new run of these parameters (and the fields waiting for reset)");
  ImGui::SameLine();
  if (ImGui::Button("checkpoint")) sendSimple(c.engine, K::Checkpoint);

  static bool flatOut = true;
  static int perFrame = 20;
  if (ImGui::Checkbox("as fast as possible", &flatOut) && flatOut && c.stepsPerFrame > 0) {
    c.stepsPerFrame = 0;
    sendSimple(c.engine, K::Resume);
  }
  if (!flatOut) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
    ImGui::SliderInt("steps/frame", &perFrame, 1, 2000, "%d", ImGuiSliderFlags_Logarithmic);
    if (!st.paused || c.stepsPerFrame > 0) {  // running: at this pace
      if (c.stepsPerFrame == 0) sendSimple(c.engine, K::Pause);
      c.stepsPerFrame = perFrame;
    }
  }

  ImGui::Separator();
  ImGui::TextWrapped("folder: %s", st.folder.c_str());
  ImGui::Text("strain %.3f   step %lld   samples %lld", st.strain, static_cast<long long>(st.step),
              static_cast<long long>(st.samples));
  const char* phase = phaseName(c.snapshot.phase);
  ImGui::Text("%s%s", phase, st.done ? " (ended: final files written)" : "");
  if (st.failure) ImGui::TextColored(kRed, "stopped: %s", st.failure->c_str());
  if (!st.lastError.empty()) ImGui::TextColored(kRed, "refused: %s", st.lastError.c_str());
  if (!st.lastMessage.empty()) ImGui::TextWrapped("%s", st.lastMessage.c_str());
  ImGui::Separator();
  drawRewind(c);
}

}  // namespace shearlab
