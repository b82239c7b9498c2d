// The live plots: mu, phi, chi, L and the dissipation split against strain, with the steady
// window and its means once the criterion holds, and the mu(J), phi(J) points reached since
// the window opened. The criterion is judged on the samples since the last parameter change.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/steady_state.h"
#include "engine/run/engine_thread.h"
#include "render/fonts.h"

namespace shearlab {

struct SteadyPoint {
  std::string key;  // the run and its parameters
  double mu_p = 0;
  Estimate J, mu, phi;
};

class LivePlots {
 public:
  // Takes the engine's history; re-judges the steady state at most every `everySeconds`.
  void update(const EngineStatus& status, double nowSeconds, double everySeconds = 0.5);
  void draw(float width, float height, Glyphs glyphs) const;
  const std::optional<SteadyState>& steady() const { return steady_; }
  const std::vector<SteadyPoint>& points() const { return points_; }
  double judgedFrom() const { return from_; }

 private:
  std::shared_ptr<const std::vector<Sample>> history_;
  std::string sceneKey_;
  double from_ = 0;  // strain of the last parameter change of this history
  double lastJudged_ = -1e9;
  size_t judgedSamples_ = 0;
  std::optional<SteadyState> steady_;
  std::vector<SteadyPoint> points_;
};

}  // namespace shearlab
