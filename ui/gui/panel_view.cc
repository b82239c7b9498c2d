// The view: colour mode (its legend is drawn in the frame, as in the PNGs), zoom and pan, and
// what is drawn.
#include <imgui.h>

#include "panels.h"
#include "render/color_mode_registry.h"

namespace shearlab {

void drawViewPanel(PanelContext& c) {
  ViewState& v = c.view;
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 6);
  if (ImGui::BeginCombo("colour", v.colorMode.c_str())) {
    for (const std::string& name : colorModeNames())
      if (ImGui::Selectable(name.c_str(), name == v.colorMode)) v.colorMode = name;
    ImGui::EndCombo();
  }
  if (v.colorMode == "nonaffine") ImGui::Checkbox("arrows of V - V^a", &v.mode.arrows);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 6);
  ImGui::InputDouble("colour bar top (0: auto)", &v.mode.range, 0, 0, "%.3g");
  if (v.mode.range < 0) v.mode.range = 0;
  ImGui::Checkbox("contacts", &v.view.contacts);
  ImGui::SameLine();
  ImGui::Checkbox("rotation marks", &v.view.rotationMarks);
  ImGui::SameLine();
  ImGui::Checkbox("walls", &v.view.walls);
  ImGui::Checkbox("periodic images", &v.view.periodicImages);
  ImGui::SameLine();
  ImGui::Text("zoom %.2fx", v.view.zoom);
  ImGui::SameLine();
  if (ImGui::SmallButton("fit")) v.resetZoom();
  ImGui::TextDisabled("wheel: zoom, drag: pan, click: inspect a disk");
}

}  // namespace shearlab
