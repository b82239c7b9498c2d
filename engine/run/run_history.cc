// Run's history in memory and in new folders: rewind points and branches.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/binary_io.h"
#include "engine/io/preset.h"
#include "engine/scene/scene_schema.h"
#include "run.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<char> savedState(const Simulation& sim) {
  BinaryWriter w;
  sim.save(w);
  return w.bytes();
}

std::unique_ptr<Simulation> restoredState(const Scene& scene, const std::vector<char>& bytes,
                                          int threads) {
  BinaryReader in(bytes.data(), bytes.size());
  return Simulation::restore(scene, in, threads);
}

// The first `bytes` bytes of a log: its header (without "type") and the lines after it.
std::pair<json, std::string> splitLog(const std::string& path, int64_t bytes) {
  std::ifstream f(path, std::ios::binary);
  std::string text(static_cast<size_t>(bytes), '\0');
  if (!f.read(text.data(), bytes)) throw RunInputError("cannot read " + path + " to branch from");
  const size_t end = text.find('\n');
  json header = json::parse(text.substr(0, end));
  header.erase("type");
  return {header, end == std::string::npos ? "" : text.substr(end + 1)};
}

}  // namespace

void Run::keepRewindPoints(int keep, double everyStrain) {
  if (keep < 0 || (keep > 0 && !(everyStrain > 0)))
    throw RunInputError("rewind points: keep >= 0 states, one every strain > 0");
  keepCount_ = keep;
  keepEveryStrain_ = everyStrain;
  if (static_cast<int>(kept_.size()) > keep) kept_.erase(kept_.begin(), kept_.end() - keep);
  nextKeepStrain_ = sim_->shearing() ? sim_->strain() : 0;
  keepIfDue();
}

std::vector<RewindPoint> Run::rewindPoints() const {
  std::vector<RewindPoint> points;
  for (const KeptState& k : kept_) points.push_back(k.point);
  return points;
}

void Run::keepIfDue() {
  if (keepCount_ == 0 || !sim_->shearing() || sim_->strain() + 1e-12 < nextKeepStrain_) return;
  if (!kept_.empty() && kept_.back().point.step == sim_->state().step) {
    nextKeepStrain_ = sim_->strain() + keepEveryStrain_;  // kept already (a branch's start)
    return;
  }
  KeptState k;
  k.point = {sim_->state().step, sim_->strain(), sim_->state().time};
  k.scene = sim_->scene();
  k.state = savedState(*sim_);
  k.logBytes = log_->bytes();
  k.lastEditStrain = lastEditStrain_;
  kept_.push_back(std::move(k));
  if (static_cast<int>(kept_.size()) > keepCount_) kept_.erase(kept_.begin());
  nextKeepStrain_ = sim_->strain() + keepEveryStrain_;
}

void Run::rewind(int k) {
  if (k < 1 || k > static_cast<int>(kept_.size()))
    throw RunInputError("rewind " + std::to_string(k) + ": there are " +
                        std::to_string(kept_.size()) + " rewind points (1 is the latest)");
  kept_.resize(kept_.size() - static_cast<size_t>(k) + 1);
  const KeptState& to = kept_.back();
  const int64_t fromStep = sim_->state().step;
  const double fromStrain = sim_->strain();
  sim_ = restoredState(to.scene, to.state, sim_->threads());
  log_.reset();  // closes the file before it is cut back
  log_.emplace(ObservableLog::resume(path("observables.jsonl"), to.logBytes));
  log_->writeEvent({{"event", "rewind"},
                    {"time", to.point.time},
                    {"step", to.point.step},
                    {"strain", to.point.strain},
                    {"from_step", fromStep},
                    {"from_strain", fromStrain},
                    {"scene_hash", sceneHash(to.scene)}});
  if (trajectory_) {
    trajectory_.reset();
    trajectorySchedule_.reset();
    startTrajectory(trajectoryEvery_, true);
  }
  if (frames_) {
    const int64_t step = sim_->state().step;
    nextFrameStep_ = (step / framesEverySteps_ + 1) * framesEverySteps_;
  }
  nextSteadyCheck_ = 0;
  lastEditStrain_ = to.lastEditStrain;
  skipScheduleDone();
  nextKeepStrain_ = to.point.strain + keepEveryStrain_;
}

std::unique_ptr<Run> Run::branch(const std::string& folder) const {
  if (fs::exists(folder) && fs::equivalent(folder, folder_))
    throw RunInputError("branch: '" + folder + "' is this run's own folder");
  prepareOutputFolder(folder, false, false);
  auto [header, lines] = splitLog(path("observables.jsonl"), log_->bytes());
  header["parent"] = {{"run", fs::absolute(folder_).lexically_normal().string()},
                      {"step", sim_->state().step},
                      {"strain", sim_->strain()},
                      {"time", sim_->state().time},
                      {"scene_hash", sceneHash(sim_->scene())}};
  std::unique_ptr<Run> child(new Run);
  child->folder_ = folder;
  const std::string logPath = child->path("observables.jsonl");
  {
    std::ofstream f(logPath, std::ios::binary | std::ios::trunc);
    f << headerLine(header).dump() << '\n' << lines;
    if (!f.flush()) throw RunInputError("cannot write " + logPath);
  }
  child->sim_ = restoredState(sim_->scene(), savedState(*sim_), sim_->threads());
  child->log_.emplace(ObservableLog::resume(logPath, static_cast<int64_t>(fs::file_size(logPath))));
  child->log_->writeEvent({{"event", "branch"},
                           {"time", sim_->state().time},
                           {"step", sim_->state().step},
                           {"strain", sim_->strain()},
                           {"parent", header["parent"]["run"]},
                           {"scene_hash", sceneHash(sim_->scene())}});
  child->priorSeconds_ = wallSeconds();
  child->lastEditStrain_ = lastEditStrain_;
  child->schedule_ = schedule_;
  child->nextScheduled_ = nextScheduled_;
  child->startedAt_ = child->lastCheckpointAt_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  child->trajectoryContacts_ = trajectoryContacts_;
  child->startTrajectory(trajectoryEvery_, false);
  child->keepRewindPoints(keepCount_, keepEveryStrain_);
  child->checkpoint();
  return child;
}

}  // namespace shearlab
