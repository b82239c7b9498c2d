// A run in stages: the scene field `schedule`, "STRAIN FIELD=VALUE; ...", live edits the run
// applies (and logs, source "schedule") as the shear strain passes each STRAIN. A replay does
// not apply those events again: the replayed scene carries the same schedule.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

struct ScheduledEdit {
  double strain = 0;
  std::string field;
  nlohmann::json value;
};

// The edits of `scene.schedule`, in order. Throws PresetError naming the field 'schedule' and
// the entry: bad syntax, a strain out of (0, strain] or not increasing, a field that cannot
// change while running, or a value its field refuses.
std::vector<ScheduledEdit> parseSchedule(const Scene& scene);

}  // namespace shearlab
