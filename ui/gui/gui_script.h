// `shearlab gui --script FILE`: the engine's script commands (engine_thread.h) plus the
// window's own: `color MODE`, `screenshot FILE.png`, `zoom Z`, `show contacts|marks|walls|images
// on|off`, `select DISK`, `record start|stop`. One line runs after the previous one is done (an
// engine command applied, its steps stepped, a screenshot written, a wait over), so a lecture
// demo or a test replays the same way every time.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "engine/run/engine_thread.h"

namespace shearlab {

struct ScriptStep {
  enum class Kind { Engine, Wait, Color, Screenshot, Zoom, Show, Select, Record, Quit };
  Kind kind = Kind::Engine;
  int line = 0;
  std::string text;  // the line, for messages
  EngineCommand command;
  double number = 0;  // Wait: seconds; Zoom; Select: disk id
  std::string word;   // Color: mode; Screenshot: path; Show: what; Record: start|stop
  bool on = false;    // Show
};

// Every line checked before the window opens; throws RunInputError naming the line.
std::vector<ScriptStep> parseGuiScript(const std::string& path);

// The window's side of a step: what the workbench does for it.
class ScriptTarget {
 public:
  virtual ~ScriptTarget() = default;
  virtual void setColorMode(const std::string& mode) = 0;  // throws RunInputError if unknown
  virtual void requestScreenshot(const std::string& path) = 0;
  virtual bool screenshotPending() const = 0;
  virtual void setZoom(double zoom) = 0;
  virtual void show(const std::string& what, bool on) = 0;
  virtual void select(int disk) = 0;
  virtual void record(bool start) = 0;
  virtual void close() = 0;
};

class ScriptRunner {
 public:
  ScriptRunner(std::vector<ScriptStep> steps, EngineThread& engine, ScriptTarget& target);
  // Runs the steps that can run now; call once per frame, before drawing.
  void tick(double nowSeconds);
  bool finished() const { return next_ >= steps_.size() && !waitingOnEngine_; }
  // Lines the engine refused (with its reason), for the exit code and stderr.
  const std::vector<std::string>& refusals() const { return refusals_; }

 private:
  bool busy(double now);
  void start(const ScriptStep& s, double now);
  std::vector<ScriptStep> steps_;
  EngineThread& engine_;
  ScriptTarget& target_;
  size_t next_ = 0;
  double waitUntil_ = 0;
  bool waitingOnEngine_ = false;
  int64_t refusedBefore_ = 0;
  const ScriptStep* current_ = nullptr;
  std::vector<std::string> refusals_;
};

}  // namespace shearlab
