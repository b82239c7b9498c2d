#include "observable_log.h"

#include "append_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace shearlab {

using nlohmann::json;

nlohmann::ordered_json sampleToJson(const Sample& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["type"] = "sample";
  for (const auto& [name, v] : s.fields()) {
    if (std::string(name) == "step")
      j[name] = s.step;
    else if (std::isfinite(v))
      j[name] = v;
    else
      j[name] = nullptr;  // e.g. no bulk disks: no value, not a fake one
  }
  return j;
}

Sample sampleFromJson(const json& j) {
  Sample s;
  for (const auto& [name, unused] : Sample{}.fields()) {
    (void)unused;
    const auto it = j.find(name);
    if (it == j.end()) continue;
    s.set(name, it->is_null() ? NAN : it->get<double>());
  }
  return s;
}

json observableDescriptions() {
  return {
      {"step", "shear steps since preparation"},
      {"time", "time since shear start [eta0/p]"},
      {"strain", "imposed shear strain gamma_dot t"},
      {"H", "wall gap y_t - y_b [D] (interval mean)"},
      {"sigma", "shear stress -F_x(grains->top wall)/L_x [p] (interval mean)"},
      {"sigma_bottom", "shear stress F_x(grains->bottom wall)/L_x [p] (interval mean)"},
      {"p", "normal stress F_y(grains->top wall)/L_x [p] (interval mean)"},
      {"p_bottom", "normal stress -F_y(grains->bottom wall)/L_x [p] (interval mean)"},
      {"mu", "macroscopic friction sigma/p"},
      {"J", "viscous number eta0 gamma_dot/p with the measured p"},
      {"phi", "packing fraction of the bulk slab"},
      {"L", "non-affine velocity <|V-V^a|^2>^(1/2)/(gamma_dot D), bulk disks"},
      {"L_T", "mean |u_T| over sliding bulk contacts /(gamma_dot D)"},
      {"L_R", "<|V_j-V_i|^2>^(1/2)/(gamma_dot D) over bulk contacts"},
      {"chi", "fraction of bulk contacts that slide (1 when mu_p = 0)"},
      {"z", "contacts per bulk disk"},
      {"P_ext", "power injected by the walls [p D^2 / (eta0/p)] (interval mean)"},
      {"D_visc", "viscous dissipation, exact form (interval mean)"},
      {"D_slid", "-sum u_T f_T over sliding contacts (interval mean)"},
      {"D_roll", "-sum u_T f_T over rolling contacts (interval mean)"},
      {"D_normal", "-sum u_N f_N: rate of elastic energy change (interval mean)"},
      {"energy_residual", "|P_ext - D_visc - D_slid - D_roll| / P_ext over the interval"},
      {"gamma_dot", "imposed shear rate of the interval [p/eta0]"},
      {"Omega", "sheared area L_x H [D^2] (interval mean)"},
      {"Dt_visc", "D_visc / (Omega p gamma_dot), this sample's measured p"},
      {"Dt_slid", "D_slid / (Omega p gamma_dot)"},
      {"Dt_roll", "D_roll / (Omega p gamma_dot)"},
      {"Dt_cont", "(D_slid + D_roll) / (Omega p gamma_dot); steady state: mu = Dt_visc + Dt_cont"},
      {"cont_visc_ratio",
       "D_cont / D_visc: > 1 where contact friction dominates (regime boundary 1)"},
      {"preshear", "1 while the start-up pre-shear runs (excluded from steady windows)"},
      {"overlap_max", "largest overlap h/D"},
      {"overlap_mean", "mean overlap h/D over contacts"},
      {"omega_mean", "mean angular velocity of bulk disks [p/eta0] (~ -gamma_dot/2)"},
      {"contacts", "number of contacts"},
      {"bulk_disks", "disks in the bulk slab"},
      {"bulk_contacts", "contacts in the bulk slab"},
      {"sliding_contacts", "sliding contacts in the bulk slab"},
      {"rigid_clusters",
       "pebble-game rigid clusters of >= 3 free disks (null unless rigidity_every)"},
      {"rigid_largest_share", "free disks in the largest rigid cluster / all free disks"},
      {"rigid_spanning", "1 if a rigid cluster contains both walls, else 0"},
      {"rigid_rotation",
       "rotation rate of the rigid clusters of >= 10 disks (least squares on their velocities, "
       "size-weighted) relative to the affine -gamma_dot/2, in gamma_dot: 0 turns with the flow's "
       "vorticity, 0.5 does not turn"},
      {"I", "inertial number gamma_dot D sqrt(rho / p), measured p (null unless inertial)"},
      {"St", "Stokes number I^2 / J (null unless inertial)"},
      {"E_kin", "kinetic energy of the free disks, translation + rotation, lab frame"},
      {"E_kin_na", "kinetic energy relative to the affine flow V^a, omega^a"},
      {"dEkin_dt", "interval mean of each step's E_kin change / its dt"},
      {"D_coll", "dissipation of the normal dashpots (restitution e) (interval mean)"},
      {"D_int",
       "the scheme's own term: inertial, the leapfrog's sum m dV^2 / (2 dt); "
       "overdamped_implicit, sum (F - C u) . V; null otherwise (interval mean)"},
      {"Dt_coll", "D_coll / (Omega p gamma_dot)"},
  };
}

nlohmann::ordered_json headerLine(const json& header) {
  nlohmann::ordered_json line = nlohmann::ordered_json::object();
  line["type"] = "header";
  for (const auto& [key, value] : header.items())
    if (key != "type") line[key] = value;
  return line;
}

ObservableLog ObservableLog::create(const std::string& path, const json& header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
  ObservableLog log(path, fd, 0);
  log.writeLine(headerLine(header).dump());
  return log;
}

ObservableLog ObservableLog::resume(const std::string& path, int64_t bytes) {
  if (::truncate(path.c_str(), bytes) != 0)
    throw std::runtime_error("cannot truncate '" + path + "': " + std::strerror(errno));
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND);
  if (fd < 0) throw std::runtime_error("cannot reopen '" + path + "': " + std::strerror(errno));
  return ObservableLog(path, fd, bytes);
}

ObservableLog::ObservableLog(ObservableLog&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), bytes_(o.bytes_) {
  o.fd_ = -1;
}

ObservableLog::~ObservableLog() {
  if (fd_ >= 0) ::close(fd_);
}

void ObservableLog::writeLine(const std::string& line) {
  const std::string out = line + "\n";
  appendWholeRecord(fd_, bytes_, out, path_);
  bytes_ += static_cast<int64_t>(out.size());
}

void ObservableLog::write(const Sample& s) {
  writeLine(sampleToJson(s).dump());
}

void ObservableLog::writeEvent(const nlohmann::ordered_json& event) {
  nlohmann::ordered_json line = {{"type", "event"}};
  for (const auto& [key, value] : event.items()) line[key] = value;
  writeLine(line.dump());
}

json readObservableLogHeader(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty log");
  try {
    return json::parse(line);
  } catch (const json::parse_error&) {
    throw std::runtime_error(path + ":1: the header line is not valid JSON");
  }
}

LogContents readObservableLog(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  LogContents out;
  std::string line;
  size_t number = 0;
  while (std::getline(f, line)) {
    ++number;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not valid JSON");
    }
    // Logs before "type" existed: the first line is the header, every other one a sample.
    const std::string type = j.is_object() && j.contains("type") && j["type"].is_string()
                                 ? j["type"].get<std::string>()
                                 : (number == 1 ? "header" : "sample");
    if (type == "header")
      out.header = j;
    else if (type == "event")
      out.events.push_back(j);
    else if (type == "sample")
      out.samples.push_back(sampleFromJson(j));
    // Other types (events, warnings) carry no sample.
  }
  if (number == 0) throw std::runtime_error(path + ": empty log");
  return out;
}

}  // namespace shearlab
