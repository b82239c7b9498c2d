#include "progress.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/physics/simulation.h"

namespace shearlab {

using Clock = std::chrono::steady_clock;

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  return buf;
}

Progress::Progress(bool enabled, bool terminal)
    : enabled_(enabled), terminal_(terminal), start_(Clock::now()), lastDraw_(start_) {}

std::string Progress::describe(const Simulation& sim, double elapsed) {
  std::ostringstream m;
  m.precision(3);
  if (sim.phase() == Phase::Sediment || sim.phase() == Phase::Relax) {
    m << "preparing (" << sim.status() << ")";
    return m.str();
  }
  const double f = sim.shearProgress();
  const auto now = Clock::now();
  startShearTimer(sim);
  const double shearSeconds = std::chrono::duration<double>(now - shearStart_).count();
  const double stepsDone = static_cast<double>(sim.state().step - shearStepAtStart_);
  const double rate = shearSeconds > 0 ? stepsDone / shearSeconds : 0;
  const double eta =
      rate > 0 ? static_cast<double>(sim.shearSteps() - sim.state().step) / rate : NAN;
  const double pps = rate * static_cast<double>(sim.state().p.size());
  if (terminal_) {
    const int width = 24, filled = static_cast<int>(f * width);
    m << "[" << std::string(filled, '#') << std::string(width - filled, '-') << "] ";
  }
  m << static_cast<int>(100 * f) << "%  strain " << sim.strain() << "/" << sim.scene().strain
    << "  ETA " << formatDuration(eta) << "  elapsed " << formatDuration(elapsed);
  if (stepsDone > 0 && shearSeconds > 0) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "  %.2e particle-steps/s", pps);
    m << buf;
  } else {
    m << "  particle-steps/s ?";  // nothing measured yet: no made-up zero
  }
  return m.str();
}

void Progress::startShearTimer(const Simulation& sim) {
  if (shearTimerStarted_) return;
  shearTimerStarted_ = true;
  shearStart_ = Clock::now();
  shearStepAtStart_ = sim.state().step;
}

void Progress::update(const Simulation& sim) {
  if (!enabled_) return;
  // The rate is measured from the first shear step, not from the first drawn line (10 s late
  // when stderr is a file); a file also gets a line as the shear starts.
  if (!shearTimerStarted_ && sim.phase() == Phase::Shear) {
    startShearTimer(sim);
    if (!terminal_) {
      lastDraw_ = Clock::now();
      std::fprintf(
          stderr, "shearlab: %s\n",
          describe(sim, std::chrono::duration<double>(lastDraw_ - start_).count()).c_str());
      std::fflush(stderr);
      return;
    }
  }
  if ((++calls_ & 63) != 0) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - lastDraw_).count();
  if (since < (terminal_ ? 0.25 : 10.0)) return;
  lastDraw_ = now;
  const std::string line = describe(sim, std::chrono::duration<double>(now - start_).count());
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    barVisible_ = true;
  } else {
    std::fprintf(stderr, "shearlab: %s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::message(const std::string& line) {
  if (barVisible_) std::fprintf(stderr, "\r\033[K");
  barVisible_ = false;
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

void Progress::finish(const Simulation& sim) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const std::string line = describe(sim, elapsed);
  if (terminal_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "shearlab: %s\n", line.c_str());
  barVisible_ = false;
}

}  // namespace shearlab
