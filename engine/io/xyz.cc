#include "xyz.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "engine/io/checkpoint.h"

namespace shearlab {

const char kXyzProperties[] =
    "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:theta:R:1:kind:I:1:id:I:1";

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// key=value and key="value with spaces" pairs of an extended XYZ comment line; keys in lower
// case (ASE writes pbc, OVITO Lattice; both are case-insensitive by convention).
std::map<std::string, std::string> parseComment(const std::string& line) {
  std::map<std::string, std::string> out;
  size_t k = 0;
  auto blank = [&](size_t i) { return line[i] == ' ' || line[i] == '\t' || line[i] == '\r'; };
  while (k < line.size()) {
    while (k < line.size() && blank(k)) ++k;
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
      size_t sp = k;
      while (sp < line.size() && !blank(sp)) ++sp;
      value = line.substr(k, sp - k);
      k = sp;
    }
    out[lower(key)] = value;
  }
  return out;
}

// Where each quantity sits on a grain line, from the Properties string; -1 when absent.
struct Columns {
  int species = -1, pos = -1, posWidth = 0, radius = -1, velo = -1, veloWidth = 0, omega = -1,
      omegaWidth = 0, theta = -1, kind = -1, id = -1;
  int total = 0;
};

Columns parseProperties(const std::string& properties,
                        const std::function<void(std::string)>& fail) {
  std::vector<std::string> parts;
  std::stringstream in(properties);
  for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
  if (parts.size() % 3 != 0) fail("Properties must be name:type:count triples");
  Columns c;
  for (size_t k = 0; k < parts.size(); k += 3) {
    const std::string name = lower(parts[k]), type = lower(parts[k + 1]);
    int width = 0;
    try {
      width = std::stoi(parts[k + 2]);
    } catch (...) {
    }
    if (width < 1 || width > 1000) fail("bad column count in Properties for " + parts[k]);
    const bool real = type == "r", integer = type == "i", numeric = real || integer;
    auto take = [&](int& where, bool ok, const char* what) {
      if (!ok) fail("Properties column " + parts[k] + " must be " + what);
      where = c.total;
    };
    if (name == "species" || name == "element") {
      take(c.species, type == "s" && width == 1, "S:1");
    } else if (name == "pos" || name == "position" || name == "positions") {
      take(c.pos, real && (width == 2 || width == 3), "R:2 or R:3");
      c.posWidth = width;
    } else if (name == "radius" || name == "radii") {
      take(c.radius, real && width == 1, "R:1");
    } else if (name == "velo" || name == "velocity" || name == "velocities" || name == "vel") {
      take(c.velo, real && (width == 2 || width == 3), "R:2 or R:3");
      c.veloWidth = width;
    } else if (name == "omega" || name == "angular_velocity") {
      // R:3 (0, 0, omega), OVITO's Angular Velocity, since 2026-12; R:1 before.
      take(c.omega, real && (width == 1 || width == 3), "R:1 or R:3");
      c.omegaWidth = width;
    } else if (name == "theta") {
      take(c.theta, real && width == 1, "R:1");
    } else if (name == "kind") {
      take(c.kind, numeric && width == 1, "I:1");
    } else if (name == "id" || name == "identifier" || name == "particle_identifier") {
      take(c.id, numeric && width == 1, "I:1");
    }
    c.total += width;
  }
  if (c.pos < 0) fail("Properties has no pos column");
  if (c.radius < 0) fail("Properties has no radius column");
  return c;
}

// shearlab's own Properties before the kind column existed (species F / B / T).
const char kOldProperties[] = "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:1:theta:R:1:id:I:1";

}  // namespace

std::string extendedXyzFrame(const Snapshot& s) {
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
    << " -0.5\" Properties=" << kXyzProperties << " pbc=\"T F F\" Time=" << s.time
    << " Strain=" << s.strain << " Step=" << s.step << " GammaDot=" << s.gammaDot
    << " MuP=" << s.mu_p << " YBottom=" << s.yBottom << " YTop=" << s.yTop
    << " TopShift=" << s.topShift << " Scene=\"" << s.scene << "\"\n";
  for (size_t i = 0; i < s.size(); ++i)
    o << "X " << s.x[i] << ' ' << s.y[i] << " 0 " << s.R[i] << ' ' << s.vx[i] << ' ' << s.vy[i]
      << " 0 0 0 " << s.w[i] << ' ' << s.theta[i] << ' ' << static_cast<int>(s.kind[i]) << ' ' << i
      << "\n";
  return o.str();
}

void writeExtendedXyz(const std::string& path, const Snapshot& s) {
  writeFileAtomically(path, extendedXyzFrame(s));
}

std::optional<Snapshot> readExtendedXyzFrame(std::istream& f, const std::string& path,
                                             size_t& lineNo) {
  auto fail = [&](size_t line, const std::string& why) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + why);
  };
  std::string line;
  // Blank lines between frames are tolerated (some writers leave one at the end).
  do {
    if (!std::getline(f, line)) return std::nullopt;
    ++lineNo;
  } while (line.find_first_not_of(" \t\r") == std::string::npos);
  long long n = -1;
  try {
    size_t used = 0;
    n = std::stoll(line, &used);
    if (line.find_first_not_of(" \t\r", used) != std::string::npos) n = -1;
  } catch (...) {
    fail(lineNo, "expected the number of particles");
  }
  if (n < 0 || n > 100000000) fail(lineNo, "implausible number of particles");
  if (!std::getline(f, line)) fail(lineNo + 1, "missing comment line");
  const size_t commentLine = ++lineNo;
  const auto meta = parseComment(line);
  auto metaFail = [&](std::string why) { fail(commentLine, why); };
  const auto props = meta.find("properties");
  const Columns c = parseProperties(props == meta.end() ? kOldProperties : props->second, metaFail);
  Snapshot s;
  auto num = [&](const char* key, double dflt) {
    const auto it = meta.find(key);
    if (it == meta.end()) return dflt;
    try {
      return std::stod(it->second);
    } catch (...) {
      fail(commentLine, std::string("bad number for ") + key + ": '" + it->second + "'");
    }
    return dflt;
  };
  {
    std::istringstream lat(meta.count("lattice") ? meta.at("lattice") : "");
    if (!(lat >> s.Lx) || !(s.Lx > 0)) fail(commentLine, "missing or bad Lattice");
  }
  s.time = num("time", 0);
  s.strain = num("strain", 0);
  s.step = static_cast<int64_t>(num("step", 0));
  s.gammaDot = num("gammadot", 0);
  s.mu_p = num("mup", 0);
  s.yBottom = num("ybottom", 0);
  s.yTop = num("ytop", 0);
  s.topShift = num("topshift", 0);
  if (meta.count("scene")) s.scene = meta.at("scene");
  s.phase = Phase::Shear;
  for (auto* a : {&s.x, &s.y, &s.R, &s.vx, &s.vy, &s.w, &s.theta}) a->assign(n, 0.0);
  s.kind.assign(n, 0);
  std::vector<char> seen(n, 0);
  std::vector<std::string> tok;
  for (long long k = 0; k < n; ++k) {
    if (!std::getline(f, line)) fail(lineNo + 1, "file ends early");
    ++lineNo;
    tok.clear();
    std::istringstream in(line);
    for (std::string t; in >> t;) tok.push_back(t);
    if (static_cast<int>(tok.size()) < c.total)
      fail(lineNo,
           "expected " + std::to_string(c.total) + " columns, found " + std::to_string(tok.size()));
    auto real = [&](int col) {
      try {
        size_t used = 0;
        const double v = std::stod(tok[col], &used);
        if (used == tok[col].size()) return v;
      } catch (...) {
      }
      fail(lineNo, "column " + std::to_string(col + 1) + " is not a number: '" + tok[col] + "'");
      return 0.0;
    };
    long long id = k;
    if (c.id >= 0) {
      const double v = real(c.id);
      if (v != std::floor(v) || v < 0 || v >= static_cast<double>(n))
        fail(lineNo, "id out of range");
      id = static_cast<long long>(v);
      if (seen[id]) fail(lineNo, "id " + std::to_string(id) + " appears twice");
    }
    seen[id] = 1;
    s.x[id] = real(c.pos);
    s.y[id] = real(c.pos + 1);
    s.R[id] = real(c.radius);
    if (c.velo >= 0) s.vx[id] = real(c.velo), s.vy[id] = real(c.velo + 1);
    if (c.omega >= 0) s.w[id] = real(c.omega + c.omegaWidth - 1);  // the z component
    if (c.theta >= 0) s.theta[id] = real(c.theta);
    if (c.kind >= 0) {
      const double v = real(c.kind);
      if (v != 0 && v != 1 && v != 2) fail(lineNo, "kind must be 0, 1 or 2");
      s.kind[id] = static_cast<uint8_t>(v);
    } else if (c.species >= 0) {
      const std::string& sp = tok[c.species];
      s.kind[id] = sp == "B" ? 1 : sp == "T" ? 2 : 0;
    }
    if (!(s.R[id] > 0)) fail(lineNo, "radius must be positive");
  }
  return s;
}

Snapshot readExtendedXyz(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  size_t line = 0;
  auto s = readExtendedXyzFrame(f, path, line);
  if (!s) throw std::runtime_error(path + ":1: empty file");
  return std::move(*s);
}

std::vector<Snapshot> readExtendedXyzFrames(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::vector<Snapshot> frames;
  size_t line = 0;
  while (auto s = readExtendedXyzFrame(f, path, line)) frames.push_back(std::move(*s));
  return frames;
}

namespace {

void contactRows(std::ostringstream& o, const Snapshot& s) {
  for (const auto& c : s.contacts)
    o << c.i << ' ' << c.j << ' ' << c.fn << ' ' << c.ft << ' ' << c.nx << ' ' << c.ny << ' '
      << (c.sliding ? 1 : 0) << "\n";
}

// A contact line; false if it does not hold 7 columns.
bool parseContact(const std::string& line, SnapshotContact& c) {
  std::istringstream in(line);
  int sliding = 0;
  c = SnapshotContact{};
  if (!(in >> c.i >> c.j >> c.fn >> c.ft >> c.nx >> c.ny >> sliding)) return false;
  c.sliding = sliding != 0;
  return true;
}

}  // namespace

void writeContacts(const std::string& path, const Snapshot& s) {
  std::ostringstream o;
  o.precision(17);
  o << "# i j fn ft nx ny sliding (ids of the XYZ file; force on j from i = fn n + ft t)\n";
  contactRows(o, s);
  writeFileAtomically(path, o.str());
}

std::string contactsBlock(const Snapshot& s) {
  std::ostringstream o;
  o.precision(17);
  o << "# Step=" << s.step << " Strain=" << s.strain << " Time=" << s.time
    << " Contacts=" << s.contacts.size()
    << " columns: i j fn ft nx ny sliding (ids of the XYZ frame of the same Step; force on j "
       "from i = fn n + ft t)\n";
  contactRows(o, s);
  return o.str();
}

std::vector<ContactsFrame> readContactsFrames(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::vector<ContactsFrame> frames;
  std::string line;
  size_t number = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(f, line)) {
    ++number;
    if (line.empty()) continue;
    const std::map<std::string, std::string> keys =
        parseComment(line.size() > 1 && line[0] == '#' ? line.substr(1) : std::string());
    if (!keys.count("step") || !keys.count("contacts"))
      fail("expected a block header '# Step=N ... Contacts=K'");
    ContactsFrame frame;
    long long count = -1;
    try {
      frame.step = std::stoll(keys.at("step"));
      count = std::stoll(keys.at("contacts"));
      if (keys.count("strain")) frame.strain = std::stod(keys.at("strain"));
      if (keys.count("time")) frame.time = std::stod(keys.at("time"));
    } catch (const std::exception&) {
      fail("bad Step, Contacts, Strain or Time in the block header");
    }
    if (count < 0) fail("negative Contacts");
    for (long long k = 0; k < count; ++k) {
      if (!std::getline(f, line)) fail("the block of Step=" + keys.at("step") + " is torn");
      ++number;
      SnapshotContact c;
      if (!parseContact(line, c)) fail("expected 7 columns");
      frame.contacts.push_back(c);
    }
    frames.push_back(std::move(frame));
  }
  return frames;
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
    SnapshotContact c;
    if (!parseContact(line, c))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 7 columns");
    if (c.i < 0 || c.j < 0 || static_cast<size_t>(c.i) >= s.size() ||
        static_cast<size_t>(c.j) >= s.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": particle id out of range");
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
