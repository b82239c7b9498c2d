// Driving the `shearlab` binary from tests: scratch folders, runs with captured stderr (or
// stdout and stderr), runs in the background (to signal or kill them), waiting for files, comparing
// outputs.
#pragma once
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace shearlab::cli {

namespace fs = std::filesystem;

inline const std::string kBinary = SHEARLAB_BINARY;

// A fresh, empty folder for one test, unique to this process.
inline std::string scratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("shearlab_reliability_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void writeFile(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

struct Result {
  int code;  // exit code, or -signal if killed
  std::string err;
};

inline int exitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

// Starts the binary in the background with stderr to `errFile` and stdout to `outFile`
// (discarded by default).
inline pid_t start(const std::vector<std::string>& args, const std::string& errFile,
                   const std::string& outFile = "/dev/null") {
  std::fflush(stdout);  // or the child's freopen would write the parent's buffer a second time
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(kBinary.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen(outFile.c_str(), "w", stdout) || !freopen(errFile.c_str(), "w", stderr))
      _exit(126);
    execv(kBinary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

inline int wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return exitCode(status);
}

// Runs the binary to completion; `errFile` defaults to a file beside the test's folders.
inline Result run(const std::vector<std::string>& args, const std::string& errFile = "") {
  const std::string err =
      errFile.empty()
          ? (fs::temp_directory_path() / ("shearlab_stderr_" + std::to_string(getpid()))).string()
          : errFile;
  const int code = wait(start(args, err));
  const Result r{code, slurp(err)};
  if (errFile.empty()) fs::remove(err);
  return r;
}

// Runs the binary to completion with stdout and stderr captured apart.
struct Output {
  int code;  // exit code, or -signal if killed
  std::string out, err;
};
inline Output runCapturing(const std::vector<std::string>& args) {
  const std::string base =
      (fs::temp_directory_path() / ("shearlab_capture_" + std::to_string(getpid()))).string();
  const int code = wait(start(args, base + ".err", base + ".out"));
  const Output o{code, slurp(base + ".out"), slurp(base + ".err")};
  fs::remove(base + ".out"), fs::remove(base + ".err");
  return o;
}

// Polls `ready` every 10 ms; false if it did not come true within `seconds`.
inline bool waitFor(const std::function<bool()>& ready, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline size_t lineCount(const std::string& path) {
  std::ifstream f(path);
  return static_cast<size_t>(
      std::count(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>(), '\n'));
}

// Empty when equal, else where the two files first differ.
inline std::string firstDifference(const std::string& a, const std::string& b) {
  const std::string x = slurp(a), y = slurp(b);
  if (x == y) return "";
  size_t k = 0;
  while (k < x.size() && k < y.size() && x[k] == y[k]) ++k;
  const auto line = std::count(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), '\n') + 1;
  return a + " and " + b + " differ from byte " + std::to_string(k) + " (line " +
         std::to_string(line) + "; sizes " + std::to_string(x.size()) + ", " +
         std::to_string(y.size()) + ")";
}

}  // namespace shearlab::cli
