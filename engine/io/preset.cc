#include "preset.h"
#include "schedule.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/io/binary_io.h"
#include "engine/physics/prepare.h"
#include "engine/scene/scene_schema.h"

namespace shearlab {
namespace {

using nlohmann::json;

// Never throws: a string that is not valid UTF-8 (possible from --set) is shown with U+FFFD.
std::string shown(const json& v) {
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool validUtf8(const json& v) {
  try {
    (void)v.dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

std::string typeName(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return "integer " + shown(v);
  if (v.is_number()) return "number " + shown(v);
  if (v.is_string()) return "string " + shown(v);
  if (v.is_boolean()) return "boolean " + shown(v);
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  return "an object";
}

// JSON integers beyond 2^53 would round on their way to a double (2^53 + 1 -> 2^53), which
// would slip past the range check of an integer field whose maximum is 2^53.
bool beyondExactDoubles(const json& v) {
  constexpr uint64_t kExact = 1ULL << 53;
  if (v.is_number_unsigned()) return v.get<uint64_t>() > kExact;
  if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    return i > static_cast<int64_t>(kExact) || i < -static_cast<int64_t>(kExact);
  }
  return false;
}

// Empty string if `v` is acceptable for `f`, else the reason.
std::string checkValue(const FieldSpec& f, const json& v) {
  const std::string expected = "must be " + f.rangeText() + ", got ";
  switch (f.type) {
    case FieldType::Integer:
    case FieldType::Number: {
      if (!v.is_number()) return expected + typeName(v);
      const double x = v.get<double>();
      if (!std::isfinite(x)) return expected + "a non-finite number";
      if (f.type == FieldType::Integer && x != std::floor(x)) return expected + typeName(v);
      if (f.type == FieldType::Integer && beyondExactDoubles(v)) return expected + shown(v);
      const bool belowMin = f.minExclusive ? x <= f.min : x < f.min;
      if (belowMin || x > f.max) return expected + shown(v);
      return "";
    }
    case FieldType::Choice:
      if (!v.is_string()) return expected + typeName(v);
      for (const auto& c : f.choices)
        if (c == v.get<std::string>()) return "";
      return expected + shown(v);
    case FieldType::Boolean:
      if (!v.is_boolean()) return expected + typeName(v);
      return "";
    case FieldType::Text:
      if (!v.is_string()) return expected + typeName(v);
      // Logs and checkpoints store it as JSON, which cannot hold broken UTF-8.
      if (!validUtf8(v)) return "must be valid UTF-8 text, got " + shown(v);
      return "";
  }
  return "";
}

void setValue(const FieldSpec& f, Scene& s, const json& v) {
  if (f.type == FieldType::Integer || f.type == FieldType::Number)
    f.setNumber(s, v.get<double>());
  else if (f.type == FieldType::Boolean)
    f.setNumber(s, v.get<bool>() ? 1.0 : 0.0);
  else
    f.setText(s, v.get<std::string>());
}

[[noreturn]] void report(const std::string& origin, const std::vector<std::string>& problems) {
  std::ostringstream m;
  if (problems.size() == 1) {
    m << origin << ": " << problems.front();
  } else {
    m << origin << ": " << problems.size() << " problems:";
    for (const auto& p : problems) m << "\n  - " << p;
  }
  throw PresetError(m.str());
}

// Counts derived from several fields must stay representable: the step counter is an
// int64 (exact as a double up to 2^53) and every sample is a log line held in memory.
void checkDerivedCounts(const Scene& s, std::vector<std::string>& problems) {
  constexpr double kMaxSteps = 9007199254740992.0;  // 2^53
  constexpr double kMaxSamples = 1e7;
  std::ostringstream m;
  m.precision(3);
  const double steps = s.strain / (s.gammaDot() * s.dt());
  if (!(steps <= kMaxSteps)) {
    m << "fields 'strain', 'J', 'Delta' and 'dt_factor' give " << steps
      << " shear steps (strain / (J dt), dt = dt_factor eta0 c_d Delta); at most 2^53 = 9e15 "
         "can be counted: raise J or dt_factor, or lower strain";
    problems.push_back(m.str());
    m.str("");
  }
  const double samples = s.strain / s.sample_every;
  if (!(samples <= kMaxSamples)) {
    m << "fields 'strain' and 'sample_every' ask for " << samples
      << " samples; at most 1e7 are logged (each is a log line and stays in memory): raise "
         "'sample_every'";
    problems.push_back(m.str());
  }
}

std::vector<std::string> wholeSceneProblems(const Scene& s) {
  std::vector<std::string> problems = checkSceneConsistency(s);
  checkDerivedCounts(s, problems);
  try {
    checkBuildable(s);
  } catch (const SceneError& e) {
    problems.push_back(e.what());
  }
  try {
    parseSchedule(s);
  } catch (const PresetError& e) {
    problems.push_back(e.what());
  }
  return problems;
}

}  // namespace

Scene sceneFromJson(const json& j, const std::string& origin, Scene base) {
  if (!j.is_object())
    report(origin, {"the preset must be a JSON object {...}, got " + typeName(j)});
  std::vector<std::string> problems;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const FieldSpec* f = findField(it.key());
    if (!f) {
      const std::string near = nearestFieldName(it.key());
      problems.push_back("unknown field '" + it.key() + "'" +
                         (near.empty() ? std::string(" (see docs/presets.md for the fields)")
                                       : " (did you mean '" + near + "'?)"));
      continue;
    }
    const std::string why = checkValue(*f, it.value());
    if (!why.empty()) {
      problems.push_back("field '" + f->name + "' " + why);
      continue;
    }
    setValue(*f, base, it.value());
  }
  if (!problems.empty()) report(origin, problems);
  problems = wholeSceneProblems(base);
  if (!problems.empty()) report(origin, problems);
  return base;
}

Scene loadPreset(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw PresetError(path + ": cannot open the preset file");
  json j;
  try {
    j = json::parse(f);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto at = what.find("parse error");
    throw PresetError(path +
                      ": not valid JSON: " + (at == std::string::npos ? what : what.substr(at)));
  } catch (const json::exception& e) {  // e.g. 1e400: too large for a double
    const std::string what = e.what();
    const auto at = what.find("] ");
    throw PresetError(path + ": not a usable JSON number: " +
                      (at == std::string::npos ? what : what.substr(at + 2)));
  }
  std::string stem = path.substr(path.find_last_of('/') + 1);
  if (stem.size() > 5 && stem.substr(stem.size() - 5) == ".json") stem.resize(stem.size() - 5);
  stem = json::parse(shown(json(stem))).get<std::string>();  // the name goes into JSON files
  Scene base;
  base.name = stem;
  return recordedSceneFromJson(j, path, base);
}

void applyOverrides(Scene& s, const std::vector<std::string>& assignments) {
  if (assignments.empty()) return;
  json j = json::object();
  std::string origin;
  for (const std::string& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw PresetError("--set " + assignment + ": expected key=value");
    const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    json v;
    try {
      v = json::parse(text);
    } catch (const json::parse_error&) {
      v = text;  // a bare word: a string
    } catch (const json::exception&) {
      throw PresetError("--set " + assignment + ": not a usable number");
    }
    j[key] = v;  // a later assignment of the same field wins
    origin += (origin.empty() ? "--set " : " --set ") + assignment;
  }
  const std::string name = s.name;
  s = sceneFromJson(j, origin, s);
  s.name = name;
}

void applyOverride(Scene& s, const std::string& assignment) {
  applyOverrides(s, {assignment});
}

json sceneToJson(const Scene& s) {
  json j = json::object();
  j["name"] = s.name;
  for (const auto& f : sceneFields()) {
    if (f.type == FieldType::Integer)
      j[f.name] = static_cast<int64_t>(f.getNumber(s));
    else if (f.type == FieldType::Number)
      j[f.name] = f.getNumber(s);
    else if (f.type == FieldType::Boolean)
      j[f.name] = f.getNumber(s) != 0;
    else
      j[f.name] = f.getText(s);
  }
  return j;
}

namespace {
// Returns whether it dropped any.
bool forgetFormerDefaults(json& recorded) {
  struct FormerDefault {
    const char* field;
    double value;
  };
  // implicit_tolerance: 1e-6 until the implicit step's rounds were cut (2026-12-17).
  constexpr FormerDefault kFormer[] = {{"implicit_tolerance", 1e-6}};
  bool dropped = false;
  for (const FormerDefault& f : kFormer) {
    const auto it = recorded.find(f.field);
    if (it != recorded.end() && it->is_number() && it->get<double>() == f.value) {
      recorded.erase(it);
      dropped = true;
    }
  }
  return dropped;
}
}  // namespace

Scene recordedSceneFromJson(json j, const std::string& origin, Scene base,
                            const std::string& expectedHash) {
  try {
    Scene s = sceneFromJson(j, origin, base);
    if (expectedHash.empty() || sceneHash(s) == expectedHash) return s;
    if (!forgetFormerDefaults(j)) return s;  // the caller reports the mismatch
  } catch (const PresetError&) {
    if (!forgetFormerDefaults(j)) throw;
  }
  return sceneFromJson(j, origin, base);
}

std::string sceneHash(const Scene& s) {
  json j = json::object();
  for (const auto& f : sceneFields()) {
    if (!f.affectsResults) continue;
    // Fields added after runs were made count only when set: old runs keep their hashes.
    if (f.hashedWhenSet && f.valueText(s) == f.defaultText() &&
        !(f.alsoHashedWhen && f.alsoHashedWhen(s)))
      continue;
    if (f.type == FieldType::Integer || f.type == FieldType::Number || f.type == FieldType::Boolean)
      j[f.name] = f.getNumber(s);
    else
      j[f.name] = f.getText(s);
  }
  const std::string text = j.dump();
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(fnv1a64(text.data(), text.size())));
  return buf;
}

}  // namespace shearlab
