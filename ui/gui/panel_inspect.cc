// Inspect: the clicked (or hovered) disk's radius, velocity, non-affine velocity, spin and its
// contacts.
#include <imgui.h>

#include <cmath>

#include "panels.h"

namespace shearlab {
namespace {

const char* kindName(uint8_t k) {
  return k == 0 ? "free" : k == 1 ? "bottom wall" : "top wall";
}

}  // namespace

void drawInspectPanel(PanelContext& c) {
  const Snapshot& s = c.snapshot;
  const int i = c.view.selected;
  if (i < 0 || static_cast<size_t>(i) >= s.size()) {
    ImGui::TextDisabled("click a disk in the view");
    return;
  }
  // The affine flow: V^a = gamma_dot (y - y_bottom) x, omega^a = -gamma_dot / 2.
  const double vxAffine = s.gammaDot * (s.y[i] - s.yBottom);
  ImGui::Text("disk %d (%s)   R = %.4g D", i, kindName(s.kind[i]), s.R[i]);
  ImGui::Text("position (%.3f, %.3f)", s.x[i], s.y[i]);
  ImGui::Text("V = (%.4g, %.4g)", s.vx[i], s.vy[i]);
  ImGui::Text("V - V^a = (%.4g, %.4g)", s.vx[i] - vxAffine, s.vy[i]);
  ImGui::Text("spin omega = %.4g   omega - omega^a = %.4g", s.w[i], s.w[i] + s.gammaDot / 2);
  if (!ImGui::BeginTable("contacts", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit))
    return;
  ImGui::TableSetupColumn("with");
  ImGui::TableSetupColumn("state");
  ImGui::TableSetupColumn("f_N");
  ImGui::TableSetupColumn("|f_T|/(mu_p f_N)");
  ImGui::TableHeadersRow();
  for (const SnapshotContact& k : s.contacts) {
    if (k.i != i && k.j != i) continue;
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::Text("%d", k.i == i ? k.j : k.i);
    ImGui::TableSetColumnIndex(1);
    ImGui::TextColored(k.sliding ? ImVec4(0.84f, 0.37f, 0, 1) : ImVec4(0, 0.45f, 0.7f, 1), "%s",
                       s.mu_p == 0 ? "frictionless"
                       : k.sliding ? "sliding"
                                   : "rolling");
    ImGui::TableSetColumnIndex(2);
    ImGui::Text("%.4g", k.fn);
    ImGui::TableSetColumnIndex(3);
    if (s.mu_p > 0 && k.fn > 0)
      ImGui::Text("%.3f", std::fabs(k.ft) / (s.mu_p * k.fn));
    else
      ImGui::TextDisabled("-");
  }
  ImGui::EndTable();
}

}  // namespace shearlab
