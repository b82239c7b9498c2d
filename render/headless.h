// Frames without a screen, the API the command line uses: one PNG of a snapshot
// (`shearlab render`), or a stream of PNGs from a run (`shearlab run --frames`).
//
// Always linkable (target shearlab_headless). In a build without OSMesa every drawing entry
// point throws FramesUnavailable and framesUnavailableReason() says why, so commands can print
// a clear message instead of crashing.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/run/snapshot.h"
#include "frame_files.h"
#include "frame_recorder.h"

namespace shearlab {

struct FramesUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FrameSettings {
  int width = 1024, height = 1024;  // pixels
  std::string color = "contacts";   // colour mode (frameColorModes() lists them)
  bool arrows = false;              // nonaffine: arrows of V - V^a
  double range = 0;                 // top of the colour bar; 0 = chosen per frame
};

// "" when this build can draw off-screen; otherwise the reason, ready to print.
std::string framesUnavailableReason();
// "" when `s` can be drawn; otherwise what is wrong (unknown colour mode with the known ones,
// size out of range, or framesUnavailableReason()). Cheap: check options before a long run.
std::string checkFrameSettings(const FrameSettings& s);
// The colour modes, one "  name: summary" line each, for usage texts.
std::string frameColorModes();

// "1024x768" -> 1024, 768. False unless both are integers in [kMinFrameSide, kMaxFrameSide].
constexpr int kMinFrameSide = 16, kMaxFrameSide = 8192;
bool parseFrameSize(const std::string& text, int& width, int& height);

// One picture of `snap` (its own OSMesa context, made and destroyed here). Throws
// FramesUnavailable, std::invalid_argument for bad settings, std::runtime_error otherwise.
void renderSnapshotToPng(const Snapshot& snap, const std::string& pngPath,
                         const FrameSettings& settings);

// A recorder writing framePath(framesDir, index) for each submitted snapshot (creates the
// folder). Rendering happens on the recorder's thread with its own OSMesa context, PNG
// encoding (zlib level 1) on options.writerThreads threads. Throws as renderSnapshotToPng.
std::unique_ptr<FrameRecorder> makePngFrameRecorder(const std::string& framesDir,
                                                    const FrameSettings& settings,
                                                    FrameRecorderOptions options = {});

}  // namespace shearlab
