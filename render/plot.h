// Time-series figures drawn on the CPU (no GL context): panels stacked over a shared x axis,
// lines, a shaded x window, dashed horizontal marks, text in the text font of fonts.h (UTF-8).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "fonts.h"
#include "image.h"

namespace shearlab {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // non-finite y breaks the line
  Rgba color;
};

struct PlotMark {  // a dashed horizontal line with its label (e.g. a steady-state mean)
  double y;
  std::string label;
  Rgba color;
};

struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;
  std::vector<PlotMark> marks;
};

struct PlotSpec {
  int width = 1200, height = 1500;
  std::string title, xLabel;
  double shadeLo = NAN, shadeHi = NAN;  // shaded x window (both finite to draw it)
  std::string shadeLabel;
  std::vector<PlotPanel> panels;
};

// What the plot's font draws: write labels with withSymbols(text, plotGlyphs()).
Glyphs plotGlyphs();

// Throws std::invalid_argument for a size below 200x200 or without panels.
RgbaImage drawPlot(const PlotSpec& spec);

}  // namespace shearlab
