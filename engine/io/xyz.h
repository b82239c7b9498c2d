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

// Contacts beside an XYZ file ("i j fn ft nx ny sliding" per line, ids as in the XYZ), so a
// saved state can be drawn with its sliding and rolling contacts.
void writeContacts(const std::string& path, const Snapshot& snap);
// Reads them into `snap.contacts`; throws std::runtime_error naming the file and line.
void readContacts(const std::string& path, Snapshot& snap);
// "DIR/final.xyz" -> "DIR/final.contacts"
std::string contactsPathFor(const std::string& xyzPath);

}  // namespace shearlab
