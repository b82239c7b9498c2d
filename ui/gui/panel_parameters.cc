// Every schema field with its unit, range and text; live fields apply between two steps, the
// ones that define the particles or the box wait for a reset (marked, and listed).
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "engine/scene/scene_schema.h"
#include "panels.h"

namespace shearlab {
namespace {

void sendSet(EngineThread& engine, const std::string& field, nlohmann::json value) {
  EngineCommand c;
  c.kind = EngineCommand::Kind::Set;
  c.field = field;
  c.value = std::move(value);
  engine.send(std::move(c));
}

void tooltip(const FieldSpec& f) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
  ImGui::TextUnformatted(f.description.c_str());
  ImGui::Text("unit: %s   allowed: %s   default: %s", f.unit.empty() ? "-" : f.unit.c_str(),
              f.rangeText().c_str(), f.defaultText().c_str());
  if (!f.editable) ImGui::TextUnformatted("needs a new run: applied at reset");
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

// The widget of one field; true (and `out` set) when the user committed a new value.
bool fieldWidget(const FieldSpec& f, const Scene& scene, nlohmann::json& out) {
  const std::string id = "##" + f.name;
  ImGui::SetNextItemWidth(-1);
  switch (f.type) {
    case FieldType::Boolean: {
      bool v = f.getNumber(scene) != 0;
      if (ImGui::Checkbox(id.c_str(), &v)) {
        out = v;
        return true;
      }
      return false;
    }
    case FieldType::Choice: {
      const std::string now = f.getText(scene);
      bool changed = false;
      if (ImGui::BeginCombo(id.c_str(), now.c_str())) {
        for (const std::string& choice : f.choices)
          if (ImGui::Selectable(choice.c_str(), choice == now) && choice != now) {
            out = choice;
            changed = true;
          }
        ImGui::EndCombo();
      }
      return changed;
    }
    case FieldType::Integer: {
      long long v = std::llround(f.getNumber(scene));
      if (ImGui::InputScalar(id.c_str(), ImGuiDataType_S64, &v, nullptr, nullptr, "%lld",
                             ImGuiInputTextFlags_EnterReturnsTrue)) {
        out = static_cast<int64_t>(v);
        return true;
      }
      return false;
    }
    case FieldType::Number: {
      double v = f.getNumber(scene);
      if (ImGui::InputDouble(id.c_str(), &v, 0, 0, "%.6g", ImGuiInputTextFlags_EnterReturnsTrue)) {
        out = v;
        return true;
      }
      return false;
    }
    case FieldType::Text:
      ImGui::TextWrapped("%s", f.getText(scene).c_str());
      return false;
  }
  return false;
}

// The two knobs of the study, as logarithmic sliders: applied when the slider is let go.
void studySlider(EngineThread& engine, const Scene& scene, const char* field,
                 const std::string& label, double lo, double hi) {
  const FieldSpec* f = findField(field);
  if (!f) return;
  static double dragging[2] = {NAN, NAN};
  double& held = dragging[std::string(field) == "J" ? 1 : 0];
  double v = std::isnan(held) ? f->getNumber(scene) : held;
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 9);
  ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &v, &lo, &hi, "%.4g",
                      ImGuiSliderFlags_Logarithmic);
  tooltip(*f);
  if (ImGui::IsItemActive()) held = v;
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    sendSet(engine, field, v);
    held = NAN;
  }
}

}  // namespace

void drawParametersPanel(PanelContext& c) {
  if (!c.status.scene) return;
  const Scene& live = *c.status.scene;
  const Scene& next = c.status.nextScene ? *c.status.nextScene : live;
  studySlider(c.engine, live, "mu_p", withSymbols("friction {mu}_p", c.glyphs), 0.0, 10.0);
  studySlider(c.engine, live, "J", "viscous number J", 1e-5, 0.5);
  if (!c.status.waitingForReset.empty()) {
    std::string waiting;
    for (const auto& f : c.status.waitingForReset) waiting += " " + f;
    ImGui::TextColored(ImVec4(0.8f, 0.4f, 0.0f, 1), "waiting for reset:%s", waiting.c_str());
  }
  if (!ImGui::BeginTable("fields", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp))
    return;
  ImGui::TableSetupColumn("field", ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 1.2f);
  for (const FieldSpec& f : sceneFields()) {
    if (f.type == FieldType::Text) continue;  // name and description: the scenes panel
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    const bool waiting = std::find(c.status.waitingForReset.begin(), c.status.waitingForReset.end(),
                                   f.name) != c.status.waitingForReset.end();
    if (f.editable)
      ImGui::Text("%s", f.name.c_str());
    else
      ImGui::TextColored(waiting ? ImVec4(0.8f, 0.4f, 0.0f, 1) : ImVec4(0.45f, 0.45f, 0.45f, 1),
                         "%s [reset]", f.name.c_str());
    tooltip(f);
    ImGui::TableSetColumnIndex(1);
    nlohmann::json value;
    if (fieldWidget(f, f.editable ? live : next, value)) sendSet(c.engine, f.name, value);
    tooltip(f);
  }
  ImGui::EndTable();
}

}  // namespace shearlab
