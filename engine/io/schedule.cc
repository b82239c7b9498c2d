#include "schedule.h"

#include <sstream>

#include "engine/scene/scene_schema.h"
#include "preset.h"

namespace shearlab {
namespace {

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

std::vector<ScheduledEdit> parseSchedule(const Scene& scene) {
  std::vector<ScheduledEdit> edits;
  std::istringstream all(scene.schedule);
  std::string entry;
  Scene staged = scene;
  staged.schedule.clear();  // each edit is checked against the scene as it will be by then
  while (std::getline(all, entry, ';')) {
    entry = trimmed(entry);
    if (entry.empty()) continue;
    auto fail = [&](const std::string& why) {
      throw PresetError("field 'schedule' entry '" + entry + "': " + why +
                        " (use \"STRAIN FIELD=VALUE; ...\", e.g. \"6 J=0.01; 12 J=0.003\")");
    };
    std::istringstream in(entry);
    ScheduledEdit e;
    std::string assignment, extra;
    if (!(in >> e.strain >> assignment) || (in >> extra)) fail("not STRAIN FIELD=VALUE");
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
      fail("not STRAIN FIELD=VALUE");
    e.field = assignment.substr(0, eq);
    const std::string text = assignment.substr(eq + 1);
    e.value = nlohmann::json::parse(text, nullptr, false);
    if (e.value.is_discarded()) e.value = text;
    if (!(e.strain > 0) || e.strain > scene.strain)
      fail("the strain must be in (0, " + std::to_string(scene.strain) + "], the run's strain");
    if (!edits.empty() && !(e.strain > edits.back().strain)) fail("strains must increase");
    const FieldSpec* f = findField(e.field);
    if (!f) fail("unknown field '" + e.field + "'");
    if (!f->editable) fail("'" + e.field + "' cannot change while the run steps");
    try {
      const std::string name = staged.name;
      staged = sceneFromJson(nlohmann::json{{e.field, e.value}}, "schedule", staged);
      staged.name = name;
    } catch (const PresetError& err) {
      fail(err.what());
    }
    edits.push_back(std::move(e));
  }
  return edits;
}

}  // namespace shearlab
