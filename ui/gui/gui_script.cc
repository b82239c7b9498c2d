#include "gui_script.h"

#include <fstream>
#include <sstream>

#include "render/color_mode_registry.h"

namespace shearlab {
namespace {

using K = ScriptStep::Kind;

std::string lineError(int n, const std::string& text, const std::string& what) {
  return "script line " + std::to_string(n) + " '" + text + "': " + what;
}

bool onOff(const std::string& w, bool& on) {
  if (w == "on") return on = true, true;
  if (w == "off") return on = false, true;
  return false;
}

// A window command, or nullopt when the line is the engine's.
std::optional<ScriptStep> windowStep(std::istringstream& in, const std::string& word, int n,
                                     const std::string& text) {
  ScriptStep s;
  s.line = n;
  s.text = text;
  std::string extra;
  auto fail = [&](const std::string& what) { throw RunInputError(lineError(n, text, what)); };
  if (word == "color" || word == "colour") {
    s.kind = K::Color;
    if (!(in >> s.word)) fail("color needs a mode");
    const auto names = colorModeNames();
    bool known = false;
    for (const auto& m : names) known = known || m == s.word;
    if (!known) {
      std::string list;
      for (const auto& m : names) list += " " + m;
      fail("unknown colour mode (known:" + list + ")");
    }
  } else if (word == "screenshot") {
    s.kind = K::Screenshot;
    if (!(in >> s.word)) fail("screenshot needs a file name");
  } else if (word == "zoom") {
    s.kind = K::Zoom;
    if (!(in >> s.number) || s.number < 1) fail("zoom takes a factor >= 1");
  } else if (word == "show") {
    s.kind = K::Show;
    std::string state;
    if (!(in >> s.word >> state) || !onOff(state, s.on) ||
        (s.word != "contacts" && s.word != "marks" && s.word != "walls" && s.word != "images"))
      fail("use show contacts|marks|walls|images on|off");
  } else if (word == "select") {
    s.kind = K::Select;
    if (!(in >> s.number)) fail("select needs a disk id");
  } else if (word == "record") {
    s.kind = K::Record;
    if (!(in >> s.word) || (s.word != "start" && s.word != "stop")) fail("use record start|stop");
  } else if (word == "quit") {
    s.kind = K::Quit;
  } else {
    return std::nullopt;
  }
  if (in >> extra) fail("unexpected '" + extra + "'");
  return s;
}

}  // namespace

std::vector<ScriptStep> parseGuiScript(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw RunInputError("cannot read script '" + path + "'");
  std::vector<ScriptStep> steps;
  std::string raw;
  for (int n = 1; std::getline(f, raw); ++n) {
    std::istringstream in(raw.substr(0, raw.find('#')));
    std::string word;
    if (!(in >> word)) continue;
    if (auto s = windowStep(in, word, n, raw)) {
      steps.push_back(*s);
      continue;
    }
    ScriptStep s;
    s.line = n;
    s.text = raw;
    double wait = 0;
    try {
      const auto c = parseScriptLine(raw, wait);
      if (c) {
        s.kind = K::Engine;
        s.command = *c;
      } else {
        s.kind = K::Wait;
        s.number = wait;
      }
    } catch (const RunInputError& e) {
      throw RunInputError("script line " + std::to_string(n) + ": " + e.what() +
                          "; window commands: color MODE, screenshot FILE, zoom Z, show "
                          "contacts|marks|walls|images on|off, select DISK, record start|stop");
    }
    steps.push_back(s);
  }
  return steps;
}

ScriptRunner::ScriptRunner(std::vector<ScriptStep> steps, EngineThread& engine,
                           ScriptTarget& target)
    : steps_(std::move(steps)), engine_(engine), target_(target) {}

bool ScriptRunner::busy(double now) {
  if (now < waitUntil_) return true;
  if (target_.screenshotPending()) return true;
  if (waitingOnEngine_) {
    if (!engine_.idle()) return true;
    waitingOnEngine_ = false;
    const EngineStatus st = engine_.status();
    if (st.refused != refusedBefore_ && current_)
      refusals_.push_back("script line " + std::to_string(current_->line) + " '" + current_->text +
                          "': " + st.lastError);
  }
  return false;
}

void ScriptRunner::start(const ScriptStep& s, double now) {
  current_ = &s;
  switch (s.kind) {
    case K::Engine:
      refusedBefore_ = engine_.status().refused;
      engine_.send(s.command);
      waitingOnEngine_ = true;
      break;
    case K::Wait:
      waitUntil_ = now + s.number;
      break;
    case K::Color:
      target_.setColorMode(s.word);
      break;
    case K::Screenshot:
      target_.requestScreenshot(s.word);
      break;
    case K::Zoom:
      target_.setZoom(s.number);
      break;
    case K::Show:
      target_.show(s.word, s.on);
      break;
    case K::Select:
      target_.select(static_cast<int>(s.number));
      break;
    case K::Record:
      target_.record(s.word == "start");
      break;
    case K::Quit:
      target_.close();
      break;
  }
}

void ScriptRunner::tick(double now) {
  while (next_ < steps_.size() && !busy(now)) start(steps_[next_++], now);
  busy(now);  // collect the last engine command's verdict
}

}  // namespace shearlab
