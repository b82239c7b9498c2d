#include "color_mode_registry.h"

#include <algorithm>
#include <mutex>

#include "builtin_modes.h"

namespace shearlab {
namespace {

struct Entry {
  std::string name, summary;
  ColorModeFactory factory;
};

struct Registry {
  std::mutex mutex;
  std::vector<Entry> entries;

  // Built-ins are added here, not by static objects, which a static library would drop.
  Registry() {
    entries = {
        {"contacts", "sliding vs rolling contacts; line width ~ normal force", makeContactsMode},
        {"nonaffine", "disk colour |V - V^a| / (gamma_dot D) (viridis)", makeNonaffineMode},
        {"rotation", "disk colour (omega - omega^a) / gamma_dot (diverging)", makeRotationMode},
        {"clusters", "one colour per rolling-contact cluster", makeRollingClustersMode},
        {"rigidity", "one colour per pebble-game rigid cluster; sliding, overconstrained contacts",
         makeRigidityMode},
        {"plain", "disks only", makePlainMode},
    };
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void registerColorMode(const std::string& name, const std::string& summary,
                       ColorModeFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& e : r.entries)
    if (e.name == name) {
      e = {name, summary, std::move(factory)};
      return;
    }
  r.entries.push_back({name, summary, std::move(factory)});
}

std::unique_ptr<ColorMode> makeColorMode(const std::string& name) {
  Registry& r = registry();
  ColorModeFactory factory;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& e : r.entries)
      if (e.name == name) factory = e.factory;
  }
  return factory ? factory() : nullptr;
}

std::vector<std::string> colorModeNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& e : r.entries) names.push_back(e.name);
  return names;
}

std::string colorModeHelp() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::string text;
  for (const auto& e : r.entries) text += "  " + e.name + ": " + e.summary + "\n";
  return text;
}

}  // namespace shearlab
