// Small line and scatter charts drawn with ImGui's draw lists (no plotting library): a frame,
// the y range as numbers, a shaded window, means with their error band.
#pragma once
#include <imgui.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace shearlab {

struct PlotSeries {
  std::string label;
  std::vector<float> y;  // one per x
  ImU32 color;
};

struct PlotMean {
  double mean, error;  // error: NaN when unknown
  ImU32 color;
};

struct PlotWindow {
  double x0, x1;  // shaded: the steady window
};

// `markX`: a vertical line (the last parameter change); NaN: none.
void drawLinePlot(const char* title, const std::vector<float>& x,
                  const std::vector<PlotSeries>& series, const std::optional<PlotWindow>& window,
                  const std::vector<PlotMean>& means, ImVec2 size, double markX = NAN);

struct ScatterPoint {
  double x, y, yError;
  ImU32 color;
};

// x on a log axis (J spans decades).
void drawScatterPlot(const char* title, const std::vector<ScatterPoint>& points, ImVec2 size);

}  // namespace shearlab
