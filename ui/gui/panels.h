// The workbench's side panels, one function per panel, each drawing ImGui widgets for one
// concern and turning what the user does into engine commands or view changes.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "engine/run/engine_thread.h"
#include "render/fonts.h"
#include "view_state.h"

namespace shearlab {

class WindowRecorder;

struct PresetEntry {
  std::string path, name, description;
};

// What every panel may read or change during one frame.
struct PanelContext {
  EngineThread& engine;
  const EngineStatus& status;
  const Snapshot& snapshot;
  ViewState& view;
  WindowRecorder& recorder;
  const std::vector<PresetEntry>& presets;
  // "steps per frame" mode: the engine stays paused and the window asks for this many steps
  // each frame (0: the engine runs flat out when resumed).
  int& stepsPerFrame;
  std::string& branchFolder;
  std::string& presetSavePath;
  Glyphs glyphs;  // what the font draws: Greek labels or their ASCII names
};

// The presets in `dir` (*.json), sorted by name, with their descriptions.
std::vector<PresetEntry> findPresets(const std::string& dir);

void drawScenesPanel(PanelContext& c);
void drawParametersPanel(PanelContext& c);
void drawRunPanel(PanelContext& c);
void drawViewPanel(PanelContext& c);
void drawInspectPanel(PanelContext& c);
void drawRecordPanel(PanelContext& c);

// Sends one command of the given kind (the window's source).
void sendSimple(EngineThread& engine, EngineCommand::Kind kind, int64_t steps = 0);

}  // namespace shearlab
