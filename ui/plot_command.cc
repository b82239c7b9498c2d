#include "plot_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cli_args.h"
#include "engine/io/observable_log.h"
#include "render/headless.h"
#include "render/plot.h"
#include "render/png_io.h"
#include "run_command.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct PlotOptions {
  std::string dir, out;
  int width = 1200, height = 1500;
};

const Rgba kBlue = Rgba::hex(0x1f77b4), kOrange = Rgba::hex(0xe8710a), kGreen = Rgba::hex(0x2ca02c),
           kRed = Rgba::hex(0xc62828);

Rgba darker(Rgba c) {
  return {static_cast<uint8_t>(c.r * 0.6), static_cast<uint8_t>(c.g * 0.6),
          static_cast<uint8_t>(c.b * 0.6), 255};
}

std::string formatted(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The figure: mu, phi, J, chi, L and the normalised dissipation split against strain; the
// steady window of summary.json shaded and its means dashed (none while the run has no summary).
PlotSpec plotSpec(const LogContents& log, const json& summary, const PlotOptions& o) {
  PlotSpec spec;
  spec.width = o.width;
  spec.height = o.height;
  spec.xLabel = "strain";
  const Glyphs g = plotGlyphs();
  auto sym = [g](const std::string& text) { return withSymbols(text, g); };
  // A column's name as written in the figure: mu -> μ with the TrueType font.
  auto label = [&sym](const std::string& name) {
    for (const char* greek : {"mu", "phi", "chi"})
      if (name == greek) return sym("{" + name + "}");
    return name;
  };
  const json& par = log.header.value("parameters", json::object());
  spec.title = log.header.value("scene", std::string("run")) +
               ":  N = " + formatted("%.0f", par.value("N", NAN)) + sym(",  {mu}_p = ") +
               formatted("%g", par.value("mu_p", NAN)) +
               ",  J = " + formatted("%g", par.value("J", NAN));
  auto column = [&](const char* name) {
    PlotSeries s;
    s.name = name;
    for (const Sample& sample : log.samples) {
      s.x.push_back(sample.strain);
      double v = NAN;
      for (const auto& [field, value] : sample.fields())
        if (std::string(field) == name) v = value;
      s.y.push_back(v);
    }
    return s;
  };
  auto mean = [&](const char* name) -> double {
    if (!summary.is_object() || !summary.contains(name) || !summary[name].is_object()) return NAN;
    const json& m = summary[name].value("mean", json());
    return m.is_number() ? m.get<double>() : NAN;
  };
  auto panel = [&](const std::string& title, std::vector<std::pair<const char*, Rgba>> names) {
    PlotPanel p;
    p.title = title;
    for (const auto& [name, color] : names) {
      PlotSeries s = column(name);
      s.color = color;
      p.series.push_back(std::move(s));
      const double m = mean(name);
      if (std::isfinite(m))
        p.marks.push_back({m, "mean " + label(name) + " " + formatted("%.4g", m), darker(color)});
    }
    spec.panels.push_back(std::move(p));
  };
  panel(sym("{mu} = {sigma} / p"), {{"mu", kBlue}});
  panel(sym("{phi} (bulk packing fraction)"), {{"phi", kBlue}});
  panel(sym("J = {eta}0 {gamma_dot} / p"), {{"J", kBlue}});
  panel(sym("{chi} (sliding fraction)"), {{"chi", kBlue}});
  panel(sym("L = |V - V^a| / ({gamma_dot} D)"), {{"L", kBlue}});
  panel(sym("D / ({Omega} p {gamma_dot}):"),
        {{"Dt_visc", kGreen}, {"Dt_slid", kOrange}, {"Dt_roll", kRed}});
  if (summary.is_object() && summary.contains("steady_state")) {
    const json& st = summary["steady_state"];
    spec.shadeLo = st.value("start_strain", NAN);
    spec.shadeHi = st.value("end_strain", NAN);
    spec.shadeLabel =
        "window of the means, strain " + formatted("%.4g", spec.shadeLo) + " to " +
        formatted("%.4g", spec.shadeHi) +
        (st.value("reached", false) ? " (steady state)" : " (not steady: see summary.json)");
  } else {
    spec.shadeLabel = "no summary.json yet: no steady window";
  }
  return spec;
}

int plot(const PlotOptions& o) {
  LogContents log;
  try {
    log = readObservableLog(o.dir + "/observables.jsonl");
  } catch (const std::exception& e) {
    std::cerr << "shearlab: cannot plot '" << o.dir << "': " << e.what() << "\n";
    return kExitBadInput;
  }
  if (log.samples.size() < 2) {
    std::cerr << "shearlab: '" << o.dir << "' holds fewer than two samples: nothing to plot\n";
    return kExitBadInput;
  }
  json summary;
  if (fs::exists(o.dir + "/summary.json")) {
    try {
      summary = json::parse(std::ifstream(o.dir + "/summary.json"));
    } catch (const std::exception& e) {
      std::cerr << "shearlab: ignoring " << o.dir << "/summary.json: " << e.what() << "\n";
    }
  }
  const std::string out = o.out.empty() ? o.dir + "/plot.png" : o.out;
  try {
    writePng(out, drawPlot(plotSpec(log, summary, o)), 6);
  } catch (const std::exception& e) {
    std::cerr << "shearlab: cannot write the plot: " << e.what() << "\n";
    return kExitFailure;
  }
  std::cout << "shearlab: wrote " << out << " (" << o.width << "x" << o.height << ", "
            << log.samples.size() << " samples)\n";
  return kExitOk;
}

}  // namespace

int plotCommand(const std::vector<std::string>& args) {
  PlotOptions o;
  ArgParser parser("plot", "shearlab plot RUN_DIR [--out FILE.png] [--size WxH]",
                   "Draws a run's time series against strain into one PNG: mu, phi, J, chi, L and\n"
                   "the dissipation split D~_visc, D~_slid, D~_roll, with the steady window of\n"
                   "summary.json shaded and its means dashed. Works on an unfinished run too.");
  parser.positional("RUN_DIR", "a folder written by shearlab run", &o.dir)
      .option("--out", "FILE.png", "the picture (default RUN_DIR/plot.png)", &o.out, "-o")
      .option("--size", "WxH", "pixels (default 1200x1500, each side at least 200)",
              [&o](const std::string& v) {
                if (!parseFrameSize(v, o.width, o.height) || o.width < 200 || o.height < 200)
                  throw UsageError("--size must be WxH with sides in [200, " +
                                   std::to_string(kMaxFrameSide) + "], got '" + v + "'");
              })
      .check([&o] {
        if (!fs::is_directory(o.dir))
          throw UsageError("'" + o.dir + "' is not a folder holding a run");
        const fs::path folder = fs::path(o.out).parent_path();
        if (!o.out.empty() && !folder.empty() && !fs::is_directory(folder))
          throw UsageError("--out: output folder '" + folder.string() + "' does not exist");
      });
  return runParsed(parser, args, [&] { return plot(o); });
}

}  // namespace shearlab
