#include "live_plots.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "engine/io/preset.h"
#include "plot_widget.h"

namespace shearlab {
namespace {

// Okabe-Ito colours, as in the frames' legends.
const ImU32 kBlue = IM_COL32(0, 114, 178, 255), kOrange = IM_COL32(213, 94, 0, 255),
            kGreen = IM_COL32(0, 158, 115, 255), kPurple = IM_COL32(204, 121, 167, 255),
            kBlack = IM_COL32(30, 30, 30, 255), kSky = IM_COL32(86, 180, 233, 255);

std::vector<float> column(const std::vector<Sample>& s, double Sample::*field) {
  std::vector<float> v;
  v.reserve(s.size());
  for (const Sample& x : s) v.push_back(static_cast<float>(x.*field));
  return v;
}

Estimate valueOf(const SteadyState& s, const char* name) {
  const auto it = s.values.find(name);
  return it == s.values.end() ? Estimate{NAN, NAN} : it->second;
}

}  // namespace

void LivePlots::update(const EngineStatus& st, double now, double every) {
  if (!st.history || !st.scene) return;
  const std::string key = std::to_string(st.runGeneration) + ":" + sceneHash(*st.scene);
  const bool rewound = history_ && st.history->size() < history_->size();
  history_ = st.history;
  if (key != sceneKey_ || st.lastEditStrain != from_ || rewound) {
    // The steady state of the present parameters is judged on what follows their last change.
    from_ = st.lastEditStrain;
    sceneKey_ = key;
    steady_.reset();
    lastJudged_ = -1e9;
    judgedSamples_ = 0;
  }
  if (now - lastJudged_ < every || history_->size() == judgedSamples_) return;
  lastJudged_ = now;
  judgedSamples_ = history_->size();
  std::vector<Sample> since;
  for (const Sample& s : *history_)
    if (s.strain > from_ + 1e-12) since.push_back(s);
  if (since.size() < 8) {
    steady_.reset();
    return;
  }
  steady_ = analyseSteadyState(since, criteriaOf(*st.scene));
  if (!steady_->reached) return;
  SteadyPoint p{key, st.scene->mu_p, valueOf(*steady_, "J"), valueOf(*steady_, "mu"),
                valueOf(*steady_, "phi")};
  auto same = std::find_if(points_.begin(), points_.end(),
                           [&](const SteadyPoint& q) { return q.key == key; });
  if (same != points_.end())
    *same = p;
  else
    points_.push_back(p);
}

void LivePlots::draw(float width, float height, Glyphs g) const {
  const auto title = [g](const char* text) { return withSymbols(text, g); };
  static const std::vector<Sample> none;
  const std::vector<Sample>& h = history_ ? *history_ : none;
  const std::vector<float> strain = column(h, &Sample::strain);
  std::optional<PlotWindow> window;
  const bool reached = steady_ && steady_->reached;
  if (reached) window = PlotWindow{steady_->startStrain, steady_->endStrain};
  auto mean = [&](const char* name, ImU32 color) {
    std::vector<PlotMean> m;
    if (reached) {
      const Estimate e = valueOf(*steady_, name);
      m.push_back({e.mean, e.error, color});
    }
    return m;
  };
  const float w = (width - 6 * ImGui::GetStyle().ItemSpacing.x) / 6, hh = height;
  const ImVec2 size(w, hh);
  drawLinePlot(title("{mu}").c_str(), strain, {{title("{mu}"), column(h, &Sample::mu), kBlue}},
               window, mean("mu", kBlue), size, from_);
  ImGui::SameLine();
  drawLinePlot(title("{phi}").c_str(), strain, {{title("{phi}"), column(h, &Sample::phi), kGreen}},
               window, mean("phi", kGreen), size, from_);
  ImGui::SameLine();
  drawLinePlot(title("{chi}").c_str(), strain, {{title("{chi}"), column(h, &Sample::chi), kOrange}},
               window, mean("chi", kOrange), size, from_);
  ImGui::SameLine();
  drawLinePlot("fluct.", strain,
               {{"L", column(h, &Sample::L), kBlack}, {"L_R", column(h, &Sample::L_R), kPurple}},
               window, mean("L", kBlack), size, from_);
  ImGui::SameLine();
  drawLinePlot("D~ split", strain,
               {{"visc", column(h, &Sample::Dt_visc), kSky},
                {"slid", column(h, &Sample::Dt_slid), kOrange},
                {"roll", column(h, &Sample::Dt_roll), kBlue}},
               window, {}, size, from_);
  ImGui::SameLine();
  std::vector<ScatterPoint> mu, phi;
  for (const SteadyPoint& p : points_) {
    mu.push_back({p.J.mean, p.mu.mean, p.mu.error, kBlue});
    phi.push_back({p.J.mean, p.phi.mean, p.phi.error, kGreen});
  }
  ImGui::BeginGroup();
  drawScatterPlot(title("{mu}(J), log J").c_str(), mu, ImVec2(w, hh / 2 - 2));
  drawScatterPlot(title("{phi}(J), log J").c_str(), phi, ImVec2(w, hh / 2 - 2));
  ImGui::EndGroup();
}

}  // namespace shearlab
