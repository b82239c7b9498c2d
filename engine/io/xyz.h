// Extended XYZ (OVITO, ASE): one frame with the box as Lattice/Origin, x-periodic, and per
// disk: species (F free, B bottom wall, T top wall), pos, radius, velo, omega, theta, id.
#pragma once
#include <string>

#include "../snapshot.h"

namespace shearlab {

void writeExtendedXyz(const std::string& path, const Snapshot& snap);
// Reads what writeExtendedXyz wrote (contacts are not stored in XYZ: the result has none).
// Throws std::runtime_error naming the file and line.
Snapshot readExtendedXyz(const std::string& path);

}  // namespace shearlab
