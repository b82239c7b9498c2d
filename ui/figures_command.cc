#include "figures_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "run_command.h"

#ifndef SHEARLAB_INSTALLED_FIGURES
#define SHEARLAB_INSTALLED_FIGURES "../share/shearlab/figures"  // from the executable's folder
#endif
#ifndef SHEARLAB_SOURCE_FIGURES
#define SHEARLAB_SOURCE_FIGURES ""
#endif

namespace shearlab {
namespace {

namespace fs = std::filesystem;

const char kScript[] = "shearlab_figures.py";

// The first shearlab_figures.py of the search path; empty when none exists.
std::string findScript() {
  std::error_code ec;
  for (const std::string& dir : figuresScriptSearchPath()) {
    const fs::path script = fs::path(dir) / kScript;
    if (fs::is_regular_file(script, ec)) return script.string();
  }
  return "";
}

// SHEARLAB_PYTHON, else Debian's python3 (a venv's python3 earlier on PATH may lack
// python3-matplotlib), else python3 on PATH.
std::string pythonInterpreter() {
  if (const char* p = std::getenv("SHEARLAB_PYTHON"); p && *p) return p;
  if (access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

// Runs python on the script with `args`; its exit code (128 + signal if it was killed).
int runScript(const std::string& python, const std::string& script,
              const std::vector<std::string>& args) {
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::cerr << "shearlab figures: cannot start " << python << ": " << std::strerror(errno)
              << "\n";
    return kExitFailure;
  }
  if (pid == 0) {
    execvp(python.c_str(), cargv.data());
    std::fprintf(stderr,
                 "shearlab figures: cannot run %s: %s. Install Debian's python3, "
                 "python3-matplotlib, python3-numpy and python3-pandas (apt-get install), or set "
                 "SHEARLAB_PYTHON to a python3 that has them\n",
                 python.c_str(), std::strerror(errno));
    _exit(kExitFailure);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return kExitFailure;
}

std::string searchPathText() {
  std::string text;
  for (const std::string& dir : figuresScriptSearchPath()) text += "\n  " + dir;
  return text;
}

}  // namespace

std::vector<std::string> figuresScriptSearchPath() {
  std::vector<std::string> dirs;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back((self.parent_path() / SHEARLAB_INSTALLED_FIGURES).lexically_normal().string());
    dirs.push_back((self.parent_path() / "../tools/figures").lexically_normal().string());
  }
  if (*SHEARLAB_SOURCE_FIGURES) dirs.push_back(SHEARLAB_SOURCE_FIGURES);
  return dirs;
}

int figuresCommand(const std::vector<std::string>& args) {
  std::string dir, out;
  ArgParser parser(
      "figures", "shearlab figures DIR [--out OUTDIR]",
      "Draws the figures of a sweep from DIR/sweep.csv (written by shearlab sweep) into\n"
      "OUTDIR as PNGs: the phase diagram, D_cont / D_visc, D_roll / D_slid, L, chi, L_T / L,\n"
      "L_R / L, the flow curves mu(J), phi(J), phi_c - phi, and the comparison with Boyer et\n"
      "al.; OUTDIR/fits.json holds the fitted J_c, phi_c and exponents.");
  parser.positional("DIR", "a folder written by shearlab sweep (holding sweep.csv)", &dir)
      .option("--out", "OUTDIR", "where to write (default DIR/figures)", &out, "-o")
      .check([&dir] {
        if (!fs::is_directory(dir))
          throw UsageError("'" + dir +
                           "' is not a folder (a sweep's output folder holding "
                           "sweep.csv, written by shearlab sweep SWEEP.json --out DIR)");
      })
      .epilog(
          "Runs shearlab_figures.py with $SHEARLAB_PYTHON, else /usr/bin/python3 (Debian's\n"
          "python3-matplotlib, python3-numpy and python3-pandas), found in <exe dir>/../share/\n"
          "shearlab/figures (installed), else <exe dir>/../tools/figures (a build folder in the\n"
          "source tree), else the source tree shearlab was built from. Exit codes: 0 every\n"
          "figure drawn or skipped with a note (e.g. a sweep of one mu_p has no phase diagram),\n"
          "1 a figure failed, 2 bad input or a missing Python module. docs/figures.md: each\n"
          "figure and fit.\n");
  return runParsed(parser, args, [&] {
    const std::string script = findScript();
    if (script.empty()) {
      std::cerr << "shearlab figures: " << kScript << " not found; searched:" << searchPathText()
                << "\n";
      return static_cast<int>(kExitFailure);
    }
    std::vector<std::string> pass = {dir};
    if (!out.empty()) pass.insert(pass.end(), {"--out", out});
    return runScript(pythonInterpreter(), script, pass);
  });
}

}  // namespace shearlab
