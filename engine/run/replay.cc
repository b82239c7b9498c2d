#include "replay.h"

#include <sstream>

#include "engine/io/preset.h"

namespace shearlab {
namespace {

using nlohmann::json;

// Steps `run` to the point where an edit was made: a preparation step count, or a shear step.
std::optional<std::string> stepTo(Run& run, bool inShear, int64_t step) {
  const Simulation& sim = run.simulation();
  while (!sim.done()) {
    int64_t left;
    if (inShear)
      left = sim.shearing() ? step - sim.state().step : int64_t(1) << 40;
    else
      left = sim.shearing() ? 0 : step - sim.prepSteps();
    if (left <= 0) break;
    const RunEvents e = run.advance(left);
    if (e.failure) return e.failure;
  }
  return std::nullopt;
}

std::string describeDifference(size_t k, const Sample& a, const Sample& b) {
  const json ja = sampleToJson(a), jb = sampleToJson(b);
  std::ostringstream m;
  m.precision(17);
  m << "sample " << k << " (step " << b.step << ", strain " << b.strain << ") differs:";
  for (const auto& [key, value] : jb.items())
    if (!ja.contains(key) || ja.at(key) != value) {
      m << " " << key << " " << ja.value(key, json()) << " replayed, " << value << " logged";
      break;
    }
  return m.str();
}

}  // namespace

ReplayReport replayRun(const std::string& sourceDir, const RunStart& startIn) {
  LogContents log;
  try {
    log = readObservableLog(sourceDir + "/observables.jsonl");
  } catch (const std::exception& e) {
    throw RunInputError(std::string("cannot replay: ") + e.what());
  }
  json parameters = log.header.value("parameters", json::object());
  parameters.erase("name");
  Scene base;
  base.name = log.header.value("scene", "scene");
  Scene scene;
  try {
    scene = recordedSceneFromJson(parameters, sourceDir + "/observables.jsonl header", base,
                                  log.header.value("scene_hash", ""));
  } catch (const PresetError& e) {
    throw RunInputError(std::string("cannot replay: ") + e.what());
  }
  RunStart start = startIn;
  const json from = log.header.value("started_from", json());
  if (from.is_object()) start.warmFrom = from.value("run", "");
  auto run = Run::create(scene, start);
  ReplayReport report;
  report.folder = run->folder();
  for (const json& e : log.events) {
    // The replayed scene's own schedule makes the "schedule" edits again.
    if (e.value("event", "") != "set" || e.value("source", "") == "schedule") continue;
    const bool inShear = e.value("phase", "shear") == "shear" || e.value("phase", "") == "done";
    const int64_t at = inShear ? e.value("step", int64_t(0)) : e.value("prep_step", int64_t(0));
    if (auto bad = stepTo(*run, inShear, at)) {
      report.difference = "the replay stopped: " + *bad;
      return report;
    }
    run->setParameter(e.at("field").get<std::string>(), e.at("new"), "replay");
    ++report.edits;
  }
  if (!log.samples.empty()) {
    if (auto bad = stepTo(*run, true, log.samples.back().step)) {
      report.difference = "the replay stopped: " + *bad;
      return report;
    }
  }
  run->checkpoint();
  const std::vector<Sample>& replayed = run->simulation().samples();
  for (size_t k = 0; k < log.samples.size(); ++k, ++report.samples) {
    if (k >= replayed.size()) {
      report.difference = "the replay has " + std::to_string(replayed.size()) +
                          " samples, the log " + std::to_string(log.samples.size());
      break;
    }
    if (sampleToJson(replayed[k]).dump() != sampleToJson(log.samples[k]).dump()) {
      report.difference = describeDifference(k, replayed[k], log.samples[k]);
      break;
    }
  }
  return report;
}

}  // namespace shearlab
