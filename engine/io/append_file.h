// Appending a record (a log line, a trajectory frame) to a file in one go: a write that fails
// (full disk) is cut back off, so the file holds whole records whenever a run stops.
#pragma once
#include <cstdint>
#include <string>

namespace shearlab {

// Writes all of `record` to `fd` whose size is `bytesBefore`; on failure truncates the file
// back to that size and throws std::runtime_error naming `path` and the reason.
void appendWholeRecord(int fd, int64_t bytesBefore, const std::string& record,
                       const std::string& path);

}  // namespace shearlab
