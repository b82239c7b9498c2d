// Scenes: the presets with what each shows, loaded into a new run; and the current
// parameters saved as a new preset.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/io/preset.h"
#include "engine/run/sweep_plan.h"
#include "panels.h"

namespace shearlab {

namespace fs = std::filesystem;

std::vector<PresetEntry> findPresets(const std::string& dir) {
  std::vector<PresetEntry> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".json" || isSweepFile(e.path().string())) continue;
    PresetEntry p;
    p.path = e.path().string();
    p.name = e.path().stem().string();
    std::ifstream f(p.path);
    const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
    if (j.is_object() && j.contains("description") && j["description"].is_string())
      p.description = j["description"].get<std::string>();
    found.push_back(std::move(p));
  }
  std::sort(found.begin(), found.end(),
            [](const PresetEntry& a, const PresetEntry& b) { return a.name < b.name; });
  return found;
}

namespace {

// The scene as a preset file: every field, so it reproduces this run's parameters.
std::string savePreset(const Scene& scene, const std::string& path) {
  if (path.empty()) return "give the preset a file name";
  if (fs::exists(path)) return path + " exists: choose another name";
  nlohmann::json j = sceneToJson(scene);
  j["name"] = fs::path(path).stem().string();
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  return f ? "saved " + path : "cannot write " + path;
}

}  // namespace

void drawScenesPanel(PanelContext& c) {
  static std::string saveMessage;
  if (c.presets.empty()) ImGui::TextDisabled("no presets found");
  for (const PresetEntry& p : c.presets) {
    ImGui::PushID(p.path.c_str());
    if (ImGui::SmallButton("load")) {
      EngineCommand load;
      load.kind = EngineCommand::Kind::Load;
      load.path = p.path;
      c.engine.send(load);
    }
    ImGui::SameLine();
    ImGui::TextUnformatted(p.name.c_str());
    if (!p.description.empty() && ImGui::IsItemHovered()) {
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
      ImGui::TextUnformatted(p.description.c_str());
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
    ImGui::PopID();
  }
  if (c.status.scene && !c.status.scene->description.empty()) {
    ImGui::Separator();
    ImGui::TextWrapped("%s: %s", c.status.scene->name.c_str(), c.status.scene->description.c_str());
  }
  ImGui::Separator();
  char path[512];
  std::snprintf(path, sizeof path, "%s", c.presetSavePath.c_str());
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 8);
  if (ImGui::InputText("##savepreset", path, sizeof path)) c.presetSavePath = path;
  ImGui::SameLine();
  if (ImGui::Button("save preset") && c.status.scene)
    saveMessage = savePreset(*c.status.scene, c.presetSavePath);
  if (!saveMessage.empty()) ImGui::TextWrapped("%s", saveMessage.c_str());
}

}  // namespace shearlab
