#include "gui_launcher.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "run_command.h"

namespace shearlab {

int guiCommand(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string gui = (self.parent_path() / "shearlab-gui").string();
  if (ec || access(gui.c_str(), X_OK) != 0) {
    for (const std::string& a : args)
      if (a == "--help" || a == "-h") {  // help is an answer, not a failure
        std::printf(
            "usage: shearlab gui [PRESET | RUN_DIR] [--out DIR] [--script FILE] ...\n\n"
            "The interactive workbench. This shearlab was built without it (%s is "
            "missing): install libglfw3-dev and libgl-dev and reconfigure.\n\n"
            "  -h, --help  this help\n",
            gui.c_str());
        return kExitOk;
      }
    std::fprintf(stderr,
                 "shearlab gui: this shearlab was built without the window (%s is missing): "
                 "install libglfw3-dev and libgl-dev and reconfigure; `shearlab run PRESET "
                 "--frames` makes the same pictures headless\n",
                 gui.c_str());
    return kExitBadInput;
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(gui.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(gui.c_str(), argv.data());
  std::fprintf(stderr, "shearlab gui: cannot start %s: %s\n", gui.c_str(), std::strerror(errno));
  return kExitFailure;
}

}  // namespace shearlab
