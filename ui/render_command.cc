#include "render_command.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "engine/io/observable_log.h"
#include "engine/io/xyz.h"
#include "render/headless.h"
#include "run_command.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RenderCommandOptions {
  std::string state, out, contacts;
  FrameSettings frame;
  bool help = false;
};

const char kUsage[] =
    "usage: shearlab render STATE.xyz --out FRAME.png [--color MODE] [--size WxH] [--arrows]\n"
    "                       [--range X] [--contacts FILE]";

std::string usageWithModes() {
  return std::string(kUsage) + "\n  --color MODE     colour mode (default contacts):\n" +
         frameColorModes() +
         "  --size WxH       pixels (default 1024x1024)\n"
         "  --arrows         nonaffine: arrows of V - V^a\n"
         "  --range X        top of the colour bar (default: chosen from the state)\n"
         "  --contacts FILE  contacts to draw (default: STATE.contacts beside STATE.xyz)\n";
}

RenderCommandOptions parseOptions(const std::vector<std::string>& args) {
  RenderCommandOptions o;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size()) throw BadInput(a + " needs a value\n" + kUsage);
      return args[++k];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--color" || a == "--colour") {
      o.frame.color = value();
    } else if (a == "--size") {
      const std::string v = value();
      if (!parseFrameSize(v, o.frame.width, o.frame.height))
        throw BadInput("--size must be WIDTHxHEIGHT with each side in " +
                       std::to_string(kMinFrameSide) + ".." + std::to_string(kMaxFrameSide) +
                       ", got '" + v + "'");
    } else if (a == "--arrows") {
      o.frame.arrows = true;
    } else if (a == "--range") {
      const std::string v = value();
      try {
        size_t used = 0;
        o.frame.range = std::stod(v, &used);
        if (used != v.size()) o.frame.range = -1;
      } catch (...) {
        o.frame.range = -1;
      }
      if (!(o.frame.range > 0) || !std::isfinite(o.frame.range))
        throw BadInput("--range must be a positive number, got '" + v + "'");
    } else if (a == "--contacts") {
      o.contacts = value();
    } else if (!a.empty() && a[0] == '-') {
      throw BadInput("unknown option " + a + "\n" + kUsage);
    } else if (o.state.empty()) {
      o.state = a;
    } else {
      throw BadInput("unexpected argument " + a + "\n" + kUsage);
    }
  }
  if (o.help) return o;
  if (o.state.empty()) throw BadInput(std::string("missing STATE.xyz\n") + kUsage);
  if (o.out.empty()) throw BadInput(std::string("missing --out FRAME.png\n") + kUsage);
  const fs::path folder = fs::path(o.out).parent_path();
  if (!folder.empty() && !fs::is_directory(folder))
    throw BadInput("output folder '" + folder.string() + "' does not exist");
  return o;
}

// The saved state with its contacts and, when the run's log sits beside it, the last sample
// taken at or before the state's strain (for the mu, phi, J, chi overlay).
Snapshot loadState(const RenderCommandOptions& o) {
  Snapshot snap;
  try {
    snap = readExtendedXyz(o.state);
  } catch (const std::exception& e) {
    throw BadInput(std::string("cannot read the state: ") + e.what());
  }
  const std::string contacts = o.contacts.empty() ? contactsPathFor(o.state) : o.contacts;
  if (fs::exists(contacts)) {
    try {
      readContacts(contacts, snap);
    } catch (const std::exception& e) {
      throw BadInput(std::string("cannot read the contacts: ") + e.what());
    }
  } else if (!o.contacts.empty()) {
    throw BadInput("contacts file '" + contacts + "' does not exist");
  } else {
    std::cerr << "shearlab: no contacts file '" << contacts << "': drawing the disks only\n";
  }
  const fs::path log = fs::path(o.state).parent_path() / "observables.jsonl";
  if (fs::exists(log)) {
    try {
      for (const Sample& s : readObservableLog(log.string()).samples)
        if (s.strain <= snap.strain + 1e-9) snap.latest = s;
    } catch (const std::exception& e) {
      std::cerr << "shearlab: ignoring " << log.string() << ": " << e.what() << "\n";
    }
  }
  return snap;
}

int render(const RenderCommandOptions& o) {
  if (o.help) {
    std::cout << usageWithModes();
    return kExitOk;
  }
  const std::string unavailable = framesUnavailableReason();
  if (!unavailable.empty()) {
    std::cerr << "shearlab: " << unavailable << "\n";
    return kExitFailure;
  }
  const std::string problem = checkFrameSettings(o.frame);
  if (!problem.empty()) throw BadInput(problem);
  const Snapshot snap = loadState(o);
  renderSnapshotToPng(snap, o.out, o.frame);
  std::cout << "shearlab: wrote " << o.out << " (" << o.frame.width << "x" << o.frame.height << ", "
            << o.frame.color << ", " << snap.size() << " grains, " << snap.contacts.size()
            << " contacts)\n";
  return kExitOk;
}

}  // namespace

int renderCommand(const std::vector<std::string>& args) {
  try {
    return render(parseOptions(args));
  } catch (const BadInput& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "shearlab: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "shearlab: render failed: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace shearlab
