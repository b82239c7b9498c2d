#include "sweep_table.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/checkpoint.h"

namespace shearlab {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* const kFailureFile = "sweep_failure.json";

// Summary observables in the table, each as NAME and NAME_err.
const char* const kObservables[] = {
    "mu", "phi", "J",       "L",       "L_T",     "L_R",     "chi",
    "z",  "p",   "Dt_visc", "Dt_cont", "Dt_slid", "Dt_roll", "cont_visc_ratio"};

json readJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::parse_error&) {
    return nullptr;
  }
}

json meanOf(const json& summary, const char* name, const char* part) {
  if (!summary.contains(name) || !summary.at(name).is_object()) return nullptr;
  const json& v = summary.at(name);
  return v.contains(part) ? v.at(part) : json(nullptr);
}

// D_roll / D_slid with the error of a ratio of independent means.
void rollSlidRatio(const json& summary, json& row) {
  const json r = meanOf(summary, "D_roll", "mean"), s = meanOf(summary, "D_slid", "mean");
  row["roll_slid_ratio"] = row["roll_slid_ratio_err"] = nullptr;
  if (!r.is_number() || !s.is_number() || s.get<double>() == 0) return;
  const double q = r.get<double>() / s.get<double>();
  row["roll_slid_ratio"] = q;
  const json er = meanOf(summary, "D_roll", "error"), es = meanOf(summary, "D_slid", "error");
  if (er.is_number() && es.is_number() && r.get<double>() != 0)
    row["roll_slid_ratio_err"] = std::abs(q) * std::hypot(er.get<double>() / r.get<double>(),
                                                          es.get<double>() / s.get<double>());
}

std::string csvCell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_number()) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v.get<double>());
    return b;
  }
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

const char* pointStateName(PointState s) {
  switch (s) {
    case PointState::Pending:
      return "pending";
    case PointState::Resumable:
      return "pending";  // started, resumes from its checkpoint
    case PointState::Done:
      return "done";
    case PointState::Failed:
      return "failed";
  }
  return "pending";
}

std::string pointFolder(const std::string& sweepDir, const SweepPoint& p) {
  return (fs::path(sweepDir) / "points" / p.name).string();
}

PointStatus pointStatus(const std::string& sweepDir, const SweepPoint& p) {
  const fs::path dir = pointFolder(sweepDir, p);
  PointStatus st;
  if (fs::exists(dir / "summary.json")) {
    st.state = PointState::Done;
  } else if (const json f = readJson(dir / kFailureFile); !f.is_null()) {
    st.state = PointState::Failed;
    st.diagnosis = f.value("diagnosis", "");
  } else if (fs::exists(dir / "checkpoint.bin")) {
    st.state = PointState::Resumable;
  }
  return st;
}

void markFailed(const std::string& sweepDir, const SweepPoint& p, int exitCode,
                const std::string& diagnosis) {
  const fs::path dir = pointFolder(sweepDir, p);
  fs::create_directories(dir);
  writeFileAtomically((dir / kFailureFile).string(),
                      json{{"exit_code", exitCode}, {"diagnosis", diagnosis}}.dump(2) + "\n");
}

void clearFailed(const std::string& sweepDir, const SweepPoint& p) {
  fs::remove(fs::path(pointFolder(sweepDir, p)) / kFailureFile);
}

std::vector<std::string> sweepColumns(const SweepPlan& plan) {
  std::vector<std::string> c = {"point", "chain", "status", "steady", "mu_p",
                                "J_set", "N",     "seed",   "strain"};
  for (const char* name : kObservables) {
    c.push_back(name);
    c.push_back(std::string(name) + "_err");
  }
  for (const char* extra : {"roll_slid_ratio", "roll_slid_ratio_err", "energy_residual",
                            "wall_seconds", "particle_steps", "dir", "diagnosis"})
    c.push_back(extra);
  for (const std::string& k : plan.varied)
    if (k != "mu_p" && k != "J" && k != "N" && k != "seed" && k != "strain") c.push_back(k);
  return c;
}

json sweepRows(const SweepPlan& plan, const std::string& sweepDir) {
  json rows = json::array();
  for (const SweepPoint& p : plan.points) {
    const PointStatus st = pointStatus(sweepDir, p);
    const json summary = st.state == PointState::Done
                             ? readJson(fs::path(pointFolder(sweepDir, p)) / "summary.json")
                             : json(nullptr);
    json row = json::object();
    row["point"] = p.name;
    row["chain"] = p.chain;
    row["status"] = pointStateName(st.state);
    row["steady"] =
        summary.is_object() ? json(summary["steady_state"].value("reached", false)) : json(nullptr);
    row["mu_p"] = p.scene.mu_p;
    row["J_set"] = p.scene.J;
    row["N"] = p.scene.N;
    row["seed"] = p.scene.seed;
    row["strain"] = p.scene.strain;
    for (const char* name : kObservables) {
      row[name] = summary.is_object() ? meanOf(summary, name, "mean") : json(nullptr);
      row[std::string(name) + "_err"] =
          summary.is_object() ? meanOf(summary, name, "error") : json(nullptr);
    }
    rollSlidRatio(summary.is_object() ? summary : json::object(), row);
    const json cost = summary.is_object() ? summary.value("cost", json::object()) : json::object();
    row["energy_residual"] =
        summary.is_object() ? summary.value("energy_residual", json(nullptr)) : json(nullptr);
    row["wall_seconds"] = cost.value("wall_seconds", json(nullptr));
    row["particle_steps"] = cost.value("particle_steps", json(nullptr));
    row["dir"] = "points/" + p.name;
    row["diagnosis"] = st.diagnosis.empty() ? json(nullptr) : json(st.diagnosis);
    for (const auto& [k, v] : p.fields)
      if (!row.contains(k)) row[k] = v;
    rows.push_back(std::move(row));
  }
  return rows;
}

json writeSweepTable(const SweepPlan& plan, const std::string& sweepDir) {
  const json rows = sweepRows(plan, sweepDir);
  const std::vector<std::string> columns = sweepColumns(plan);
  std::ostringstream csv;
  for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
  csv << "\n";
  for (const json& row : rows) {
    for (size_t i = 0; i < columns.size(); ++i)
      csv << (i ? "," : "") << csvCell(row.value(columns[i], json(nullptr)));
    csv << "\n";
  }
  writeFileAtomically((fs::path(sweepDir) / "sweep.csv").string(), csv.str());
  const json doc = {{"sweep", plan.file},
                    {"preset", plan.presetFile},
                    {"description", plan.description},
                    {"columns", columns},
                    {"points", rows}};
  writeFileAtomically((fs::path(sweepDir) / "sweep.json").string(), doc.dump(2) + "\n");
  return rows;
}

}  // namespace shearlab
