#include "render_command.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "cli_args.h"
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
};

ArgParser renderParser(RenderCommandOptions& o) {
  ArgParser p(
      "render",
      "shearlab render STATE.xyz --out FRAME.png [--color MODE] [--size WxH] [--arrows]\n"
      "                       [--range X] [--contacts FILE]",
      "Draws one picture of a saved state (final.xyz, or a file re-written by OVITO or ASE)\n"
      "off-screen, with its contacts from STATE.contacts when that file exists.");
  p.positional("STATE.xyz", "the state: extended XYZ with pos and radius columns", &o.state)
      .option("--out", "FRAME.png", "the picture to write", &o.out, "-o")
      .option("--color", "MODE", "colour mode (default contacts; the modes are listed below)",
              &o.frame.color)
      .option("--colour", "MODE", "same as --color", &o.frame.color)
      .option("--size", "WxH", "pixels (default 1024x1024)",
              [&o](const std::string& v) {
                if (!parseFrameSize(v, o.frame.width, o.frame.height))
                  throw UsageError("--size must be WIDTHxHEIGHT with each side in " +
                                   std::to_string(kMinFrameSide) + ".." +
                                   std::to_string(kMaxFrameSide) + ", got '" + v + "'");
              })
      .flag("--arrows", "nonaffine: arrows of V - V^a", &o.frame.arrows)
      .option("--range", "X", "top of the colour bar (default: chosen from the state)",
              [&o](const std::string& v) {
                o.frame.range = parseNumber("--range", v, 1e-300, 1e300, "a positive number");
              })
      .option("--contacts", "FILE", "contacts to draw (default: STATE.contacts beside STATE.xyz)",
              &o.contacts)
      .check([&o] {
        if (o.out.empty()) throw UsageError("missing --out FRAME.png");
        const fs::path folder = fs::path(o.out).parent_path();
        if (!folder.empty() && !fs::is_directory(folder))
          throw UsageError("--out: output folder '" + folder.string() + "' does not exist");
      })
      .epilog("colour modes (--color):\n" + frameColorModes());
  return p;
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

int renderChecked(const RenderCommandOptions& o) {
  try {
    return render(o);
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

}  // namespace

int renderCommand(const std::vector<std::string>& args) {
  RenderCommandOptions o;
  const ArgParser parser = renderParser(o);
  return runParsed(parser, args, [&] { return renderChecked(o); });
}

}  // namespace shearlab
