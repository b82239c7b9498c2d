#include "xyz.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "../checkpoint.h"

namespace shearlab {
namespace {

const char kProperties[] = "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:1:theta:R:1:id:I:1";

char speciesOf(uint8_t kind) {
  return kind == 1 ? 'B' : kind == 2 ? 'T' : 'F';
}

std::map<std::string, std::string> parseComment(const std::string& line) {
  std::map<std::string, std::string> out;
  size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && line[k] == ' ') ++k;
    const size_t eq = line.find('=', k);
    if (eq == std::string::npos) break;
    const std::string key = line.substr(k, eq - k);
    k = eq + 1;
    std::string value;
    if (k < line.size() && line[k] == '"') {
      const size_t close = line.find('"', k + 1);
      value = line.substr(k + 1, close - k - 1);
      k = close == std::string::npos ? line.size() : close + 1;
    } else {
      const size_t sp = line.find(' ', k);
      value = line.substr(k, sp - k);
      k = sp == std::string::npos ? line.size() : sp;
    }
    out[key] = value;
  }
  return out;
}

}  // namespace

void writeExtendedXyz(const std::string& path, const Snapshot& s) {
  double yLo = INFINITY, yHi = -INFINITY;
  for (size_t i = 0; i < s.size(); ++i) {
    yLo = std::min(yLo, s.y[i] - s.R[i]);
    yHi = std::max(yHi, s.y[i] + s.R[i]);
  }
  if (s.size() == 0) yLo = yHi = 0;
  std::ostringstream o;
  o.precision(17);
  o << s.size() << "\n";
  o << "Lattice=\"" << s.Lx << " 0 0 0 " << (yHi - yLo) << " 0 0 0 1\" Origin=\"0 " << yLo
    << " -0.5\" Properties=" << kProperties << " pbc=\"T F F\" Time=" << s.time
    << " Strain=" << s.strain << " GammaDot=" << s.gammaDot << " MuP=" << s.mu_p
    << " YBottom=" << s.yBottom << " YTop=" << s.yTop << " TopShift=" << s.topShift << " Scene=\""
    << s.scene << "\"\n";
  for (size_t i = 0; i < s.size(); ++i)
    o << speciesOf(s.kind[i]) << ' ' << s.x[i] << ' ' << s.y[i] << " 0 " << s.R[i] << ' ' << s.vx[i]
      << ' ' << s.vy[i] << " 0 " << s.w[i] << ' ' << s.theta[i] << ' ' << i << "\n";
  writeFileAtomically(path, o.str());
}

Snapshot readExtendedXyz(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  auto fail = [&](size_t line, const std::string& why) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + why);
  };
  std::string line;
  if (!std::getline(f, line)) fail(1, "empty file");
  long long n = -1;
  try {
    n = std::stoll(line);
  } catch (...) {
    fail(1, "expected the number of particles");
  }
  if (n < 0 || n > 100000000) fail(1, "implausible number of particles");
  if (!std::getline(f, line)) fail(2, "missing comment line");
  const auto meta = parseComment(line);
  if (meta.count("Properties") && meta.at("Properties") != kProperties)
    fail(2, "unsupported Properties (expected those shearlab writes)");
  Snapshot s;
  auto num = [&](const char* key, double dflt) {
    const auto it = meta.find(key);
    return it == meta.end() ? dflt : std::stod(it->second);
  };
  {
    std::istringstream lat(meta.count("Lattice") ? meta.at("Lattice") : "");
    if (!(lat >> s.Lx) || !(s.Lx > 0)) fail(2, "missing or bad Lattice");
  }
  s.time = num("Time", 0);
  s.strain = num("Strain", 0);
  s.gammaDot = num("GammaDot", 0);
  s.mu_p = num("MuP", 0);
  s.yBottom = num("YBottom", 0);
  s.yTop = num("YTop", 0);
  s.topShift = num("TopShift", 0);
  if (meta.count("Scene")) s.scene = meta.at("Scene");
  s.phase = Phase::Shear;
  for (auto* a : {&s.x, &s.y, &s.R, &s.vx, &s.vy, &s.w, &s.theta}) a->resize(n);
  s.kind.resize(n);
  for (long long k = 0; k < n; ++k) {
    if (!std::getline(f, line)) fail(3 + k, "file ends early");
    std::istringstream in(line);
    std::string species;
    double z, vz;
    long long id;
    double x, y, R, vx, vy, w, th;
    if (!(in >> species >> x >> y >> z >> R >> vx >> vy >> vz >> w >> th >> id))
      fail(3 + k, "expected 11 columns");
    if (id < 0 || id >= n) fail(3 + k, "id out of range");
    s.x[id] = x, s.y[id] = y, s.R[id] = R, s.vx[id] = vx, s.vy[id] = vy, s.w[id] = w;
    s.theta[id] = th;
    s.kind[id] = species == "B" ? 1 : species == "T" ? 2 : 0;
  }
  return s;
}

void writeContacts(const std::string& path, const Snapshot& s) {
  std::ostringstream o;
  o.precision(17);
  o << "# i j fn ft nx ny sliding (ids of the XYZ file; force on j from i = fn n + ft t)\n";
  for (const auto& c : s.contacts)
    o << c.i << ' ' << c.j << ' ' << c.fn << ' ' << c.ft << ' ' << c.nx << ' ' << c.ny << ' '
      << (c.sliding ? 1 : 0) << "\n";
  writeFileAtomically(path, o.str());
}

void readContacts(const std::string& path, Snapshot& s) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::string line;
  size_t number = 0;
  s.contacts.clear();
  while (std::getline(f, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    SnapshotContact c{};
    int sliding = 0;
    if (!(in >> c.i >> c.j >> c.fn >> c.ft >> c.nx >> c.ny >> sliding))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 7 columns");
    if (c.i < 0 || c.j < 0 || static_cast<size_t>(c.i) >= s.size() ||
        static_cast<size_t>(c.j) >= s.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": particle id out of range");
    c.sliding = sliding != 0;
    s.contacts.push_back(c);
  }
}

std::string contactsPathFor(const std::string& xyzPath) {
  const std::string ext = ".xyz";
  if (xyzPath.size() > ext.size() &&
      xyzPath.compare(xyzPath.size() - ext.size(), ext.size(), ext) == 0)
    return xyzPath.substr(0, xyzPath.size() - ext.size()) + ".contacts";
  return xyzPath + ".contacts";
}

}  // namespace shearlab
