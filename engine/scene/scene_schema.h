// The preset schema: one entry per field with its meaning, unit, type and allowed range. The
// parser (io/preset.*), the docs (`shearlab schema`) and the tests all read this one table.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace shearlab {

enum class FieldType { Integer, Number, Text, Choice, Boolean };

struct FieldSpec {
  std::string name;
  FieldType type;
  std::string unit;
  std::string description;
  double min = 0, max = 0;  // Integer / Number: allowed range
  bool minExclusive = false;
  std::vector<std::string> choices;  // Choice
  bool affectsResults = true;        // part of the scene hash
  bool hashedWhenSet = false;        // ... only when not at its default (a field added later)
  // With hashedWhenSet: hashed at its default too where this holds (where the field changes
  // what a scene of the older code did).
  std::function<bool(const Scene&)> alsoHashedWhen;
  bool editable = false;  // may change while the run steps (not the particles or box)
  std::function<double(const Scene&)> getNumber;  // Boolean: 0 or 1
  std::function<void(Scene&, double)> setNumber;
  std::function<std::string(const Scene&)> getText;
  std::function<void(Scene&, const std::string&)> setText;

  std::string rangeText() const;    // "in (0, 10]", "one of \"a\", \"b\"", ...
  std::string defaultText() const;  // value in a default Scene, as JSON text
  std::string valueText(const Scene& s) const;
};

const std::vector<FieldSpec>& sceneFields();
const FieldSpec* findField(const std::string& name);
// Closest known field name to a misspelt one (edit distance), or "" if nothing is close.
std::string nearestFieldName(const std::string& name);

}  // namespace shearlab
