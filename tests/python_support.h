// Running Debian's python3 with ASE or pandas from a test: the files shearlab writes must load
// in the tools users have. Missing modules skip the test on a developer machine but fail it
// under CI=true, where tools/debian-packages.txt installs them.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace shearlab::python {

// SHEARLAB_PYTHON, else Debian's interpreter (a pyenv or venv python3 earlier on PATH does not
// see python3-ase), else whatever python3 is on PATH.
inline std::string interpreter() {
  if (const char* p = std::getenv("SHEARLAB_PYTHON"); p && *p) return p;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

struct Output {
  int code;
  std::string out;  // stdout and stderr
};

// Runs `script` (written to a file beside `workDir`) with arguments; captures its output.
inline Output run(const std::string& script, const std::string& workDir,
                  const std::string& args = "") {
  const std::string file = workDir + "/script.py", out = workDir + "/script.out";
  std::ofstream(file) << script;
  const std::string cmd =
      "'" + interpreter() + "' '" + file + "' " + args + " > '" + out + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

// Empty when `module` imports, else why not.
inline std::string missing(const std::string& module) {
  const std::string cmd = "'" + interpreter() + "' -c 'import " + module + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) == 0) return "";
  return interpreter() + " cannot import " + module + " (Debian: apt-get install python3-" +
         module + ")";
}

inline bool underCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

}  // namespace shearlab::python

// Skips the test when the module is missing, unless CI=true: there it is a failure.
#define SHEARLAB_REQUIRE_PYTHON_MODULE(module)                               \
  do {                                                                       \
    const std::string why_ = ::shearlab::python::missing(module);            \
    if (!why_.empty()) {                                                     \
      if (::shearlab::python::underCi()) FAIL() << why_ << " under CI=true"; \
      GTEST_SKIP() << why_;                                                  \
    }                                                                        \
  } while (0)
