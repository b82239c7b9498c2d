#include "append_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace shearlab {

void appendWholeRecord(int fd, int64_t bytesBefore, const std::string& record,
                       const std::string& path) {
  size_t done = 0;
  while (done < record.size()) {
    const ssize_t w = ::write(fd, record.data() + done, record.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int error = w < 0 ? errno : ENOSPC;
      const int cut = ::ftruncate(fd, bytesBefore);  // best effort: no torn record stays behind
      (void)cut;
      throw std::runtime_error("cannot write to '" + path + "': " + std::strerror(error));
    }
    done += static_cast<size_t>(w);
  }
}

}  // namespace shearlab
