#include "sweep_plan.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "engine/io/preset.h"

namespace shearlab {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

using Fields = std::vector<std::pair<std::string, json>>;

const std::set<std::string> kTopLevel = {"description", "preset", "set",
                                         "grid",        "points", "warm_start"};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw SweepError("sweep file " + file + ": " + what);
}

std::string valueText(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v.get<double>());
    return b;
  }
  return v.dump();
}

// Folder-safe: letters, digits and . - + only.
std::string folderSafe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+') c = '_';
  return s;
}

// Grid keys with J innermost, so each chain's points are neighbours in the table.
std::vector<std::string> gridOrder(const json& grid) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : grid.items())
    if (k != "J") keys.push_back(k);
  if (grid.contains("J")) keys.push_back("J");
  return keys;
}

std::vector<Fields> expandGrid(const std::string& file, const json& grid) {
  if (!grid.is_object()) fail(file, "field 'grid' must be an object {\"FIELD\": [values]}");
  std::vector<Fields> rows{{}};
  for (const std::string& key : gridOrder(grid)) {
    const json& values = grid.at(key);
    if (!values.is_array() || values.empty())
      fail(file, "field 'grid." + key + "' must be a non-empty list of values");
    std::vector<Fields> next;
    for (const Fields& r : rows)
      for (const json& v : values) {
        Fields f = r;
        f.emplace_back(key, v);
        next.push_back(std::move(f));
      }
    rows = std::move(next);
  }
  return rows;
}

std::vector<Fields> listedPoints(const std::string& file, const json& points) {
  if (!points.is_array()) fail(file, "field 'points' must be a list of {\"FIELD\": value}");
  std::vector<Fields> rows;
  for (const json& p : points) {
    if (!p.is_object() || p.empty())
      fail(file, "each entry of 'points' must be a non-empty object {\"FIELD\": value}");
    Fields f;
    for (const auto& [k, v] : p.items()) f.emplace_back(k, v);
    rows.push_back(std::move(f));
  }
  return rows;
}

std::string resolveBase(const std::string& file, const json& top,
                        const std::function<std::string(const std::string&)>& resolvePreset) {
  if (!top.contains("preset") || !top.at("preset").is_string())
    fail(file, "field 'preset' (the base preset: a file or a name such as \"demo\") is required");
  const std::string preset = top.at("preset").get<std::string>();
  const fs::path beside = fs::path(file).parent_path() / preset;
  std::string path;
  if (fs::path(preset).is_relative() && fs::is_regular_file(beside))
    path = beside.string();
  else
    try {
      path = resolvePreset(preset);
    } catch (const std::exception& e) {
      fail(file, std::string("field 'preset': ") + e.what());
    }
  return fs::absolute(path).lexically_normal().string();
}

// The key of a point's chain: every field but J.
std::string chainKey(const Fields& f) {
  std::map<std::string, std::string> m;
  for (const auto& [k, v] : f)
    if (k != "J") m[k] = v.dump();
  std::string key;
  for (const auto& [k, v] : m) key += k + "=" + v + ";";
  return key;
}

}  // namespace

bool isSweepFile(const std::string& path) {
  const fs::path p(path);
  return p.extension() == ".json" && p.stem().string().rfind("sweep-", 0) == 0;
}

const SweepPoint* SweepPlan::point(const std::string& name) const {
  for (const SweepPoint& p : points)
    if (p.name == name) return &p;
  return nullptr;
}

int SweepPlan::previousInChain(const SweepPoint& p) const {
  return p.positionInChain == 0 ? -1 : chains[p.chain][p.positionInChain - 1];
}

SweepPlan loadSweep(const std::string& file,
                    const std::function<std::string(const std::string&)>& resolvePreset) {
  std::ifstream in(file);
  if (!in) throw SweepError("cannot read sweep file " + file);
  json top;
  try {
    top = json::parse(in);
  } catch (const json::parse_error& e) {
    fail(file, std::string("not valid JSON: ") + e.what());
  }
  if (!top.is_object()) fail(file, "must be a JSON object");
  for (const auto& [k, v] : top.items())
    if (!kTopLevel.count(k))
      fail(file, "unknown field '" + k +
                     "' (allowed: description, preset, set, grid, points, warm_start)");

  SweepPlan plan;
  plan.file = file;
  plan.presetFile = resolveBase(file, top, resolvePreset);
  plan.description = top.value("description", "");
  if (top.contains("warm_start")) {
    if (!top.at("warm_start").is_boolean()) fail(file, "field 'warm_start' must be true or false");
    plan.warmStart = top.at("warm_start").get<bool>();
  }
  Fields common;
  if (top.contains("set")) {
    if (!top.at("set").is_object()) fail(file, "field 'set' must be an object {\"FIELD\": value}");
    for (const auto& [k, v] : top.at("set").items()) common.emplace_back(k, v);
  }
  std::vector<Fields> rows;
  if (top.contains("grid")) rows = expandGrid(file, top.at("grid"));
  if (top.contains("points")) {
    const auto listed = listedPoints(file, top.at("points"));
    rows.insert(rows.end(), listed.begin(), listed.end());
  }
  if (rows.empty() || (rows.size() == 1 && rows[0].empty()))
    fail(file, "no points: give 'grid' (e.g. {\"mu_p\": [0, 1], \"J\": [0.1, 0.01]}) or 'points'");

  // The fields the grid and the points set name the folders and the table's extra columns.
  std::set<std::string> seen;
  for (const Fields& r : rows)
    for (const auto& [k, v] : r) seen.insert(k);
  for (const std::string& k : seen)
    if (k != "J") plan.varied.push_back(k);
  if (seen.count("J")) plan.varied.push_back("J");

  Scene base;
  try {
    base = loadPreset(plan.presetFile);
  } catch (const std::exception& e) {
    fail(file, std::string("field 'preset': ") + e.what());
  }
  std::map<std::string, int> chainOf;
  for (const Fields& r : rows) {
    SweepPoint p;
    p.index = static_cast<int>(plan.points.size());
    std::string name;
    for (const std::string& k : plan.varied)
      for (const auto& [key, v] : r)
        if (key == k) name += (name.empty() ? "" : "_") + k + valueText(v);
    p.name = folderSafe(name.empty() ? "point" + std::to_string(p.index) : name);
    if (plan.point(p.name)) fail(file, "two points are the same: " + p.name);
    p.fields = common;
    p.fields.insert(p.fields.end(), r.begin(), r.end());
    p.scene = base;
    std::vector<std::string> assignments;
    for (const auto& [k, v] : p.fields) assignments.push_back(k + "=" + v.dump());
    try {
      applyOverrides(p.scene, assignments);
    } catch (const std::exception& e) {
      fail(file, "point " + p.name + ": " + e.what());
    }
    const std::string key = plan.warmStart ? chainKey(r) : p.name;
    auto [it, fresh] = chainOf.emplace(key, static_cast<int>(plan.chains.size()));
    if (fresh) plan.chains.emplace_back();
    p.chain = it->second;
    plan.chains[p.chain].push_back(p.index);
    plan.points.push_back(std::move(p));
  }
  // Down in J within a chain: each point starts from a faster flow's state.
  for (auto& chain : plan.chains) {
    std::stable_sort(chain.begin(), chain.end(),
                     [&](int a, int b) { return plan.points[a].scene.J > plan.points[b].scene.J; });
    for (size_t i = 0; i < chain.size(); ++i)
      plan.points[chain[i]].positionInChain = static_cast<int>(i);
  }
  return plan;
}

std::vector<std::string> pointRunArguments(const SweepPlan& plan, const SweepPoint& p,
                                           const std::string& pointDir, const std::string& fromDir,
                                           int threads) {
  std::vector<std::string> a = {"run", plan.presetFile, "--out", pointDir, "--force", "--quiet"};
  for (const auto& [k, v] : p.fields) {
    a.push_back("--set");
    a.push_back(k + "=" + v.dump());
  }
  if (!fromDir.empty()) {
    a.push_back("--from");
    a.push_back(fromDir);
  }
  if (threads > 0) {
    a.push_back("--threads");
    a.push_back(std::to_string(threads));
  }
  return a;
}

std::vector<std::string> pointResumeArguments(const std::string& pointDir, int threads) {
  std::vector<std::string> a = {"run", "--resume", pointDir, "--quiet"};
  if (threads > 0) {
    a.push_back("--threads");
    a.push_back(std::to_string(threads));
  }
  return a;
}

json pointRecord(const SweepPlan& plan, const SweepPoint& p) {
  json set = json::object();
  for (const auto& [k, v] : p.fields) set[k] = v;
  json from = nullptr;
  if (const int prev = plan.warmStart ? plan.previousInChain(p) : -1; prev >= 0)
    from = plan.points[prev].name;
  return {{"preset", plan.presetFile}, {"set", set}, {"warm_start_from", from}};
}

}  // namespace shearlab
