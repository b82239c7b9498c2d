// Extended XYZ (OVITO, ASE): the box as Lattice/Origin, pbc "T F F" (x-periodic), and per
// grain: species X (ASE's dummy element, so no grain turns into an element), pos, radius,
// velo, omega (the angular velocity vector (0, 0, omega): OVITO's omega:R:3), theta, kind
// (0 free, 1 bottom wall, 2 top wall) and id. docs/outputs.md has the OVITO import settings.
#pragma once
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "engine/run/snapshot.h"

namespace shearlab {

// The Properties string shearlab writes.
extern const char kXyzProperties[];

// One frame as text: count line, comment line (box, Time, Strain, Step, ...), one line per
// grain. The unit of both final.xyz and a trajectory.
std::string extendedXyzFrame(const Snapshot& snap);
void writeExtendedXyz(const std::string& path, const Snapshot& snap);

// Reads the first frame. Accepts the columns in any order and extra columns (as OVITO or ASE
// re-write a file): needs pos and radius; velo, omega, theta, kind and id are read when present
// (id absent: file order). Without a kind column the kind comes from shearlab's older species
// F / B / T. Contacts are not stored in XYZ: the result has none. Throws std::runtime_error
// naming the file and line.
Snapshot readExtendedXyz(const std::string& path);
// Every frame of a multi-frame file (a trajectory); a torn last frame is an error.
std::vector<Snapshot> readExtendedXyzFrames(const std::string& path);
// The next frame from `in` (`name` and `line` for messages; `line` counts lines read so far);
// nullopt at a clean end of input.
std::optional<Snapshot> readExtendedXyzFrame(std::istream& in, const std::string& name,
                                             size_t& line);

// Contacts beside an XYZ file ("i j fn ft nx ny sliding" per line, ids as in the XYZ), so a
// saved state can be drawn with its sliding and rolling contacts.
void writeContacts(const std::string& path, const Snapshot& snap);
// Reads them into `snap.contacts`; throws std::runtime_error naming the file and line.
void readContacts(const std::string& path, Snapshot& snap);

// One frame's contacts as a block of DIR/trajectory.contacts: final.contacts' format with the
// frame's Step, Strain, Time and number of contacts in its first (comment) line,
//   # Step=200 Strain=0.5 Time=1.25 Contacts=2 columns: i j fn ft nx ny sliding (...)
//   0 1 0.81 0.12 0.6 0.8 0
//   ...
// so that a block alone is a valid final.contacts.
std::string contactsBlock(const Snapshot& snap);
struct ContactsFrame {
  int64_t step = -1;
  double strain = 0, time = 0;
  std::vector<SnapshotContact> contacts;
};
// Every block of a trajectory.contacts file; a torn last block is an error (runtime_error
// naming the file and line).
std::vector<ContactsFrame> readContactsFrames(const std::string& path);
// "DIR/final.xyz" -> "DIR/final.contacts"
std::string contactsPathFor(const std::string& xyzPath);

}  // namespace shearlab
