// The Python of `shearlab figures` from tests: the source tree's tools/figures, Debian's python3,
// and its modules (missing: the test is skipped here, and fails under CI=true).
#pragma once
#include <cstdlib>
#include <string>

#include "python_support.h"

namespace shearlab::figures {

inline const std::string kToolsDir = std::string(SHEARLAB_SOURCE_DIR) + "/tools/figures";

// A Python prologue that imports the figures modules from the source tree.
inline std::string prologue() {
  return "import json, sys\nsys.dont_write_bytecode = True\nsys.path.insert(0, '" + kToolsDir +
         "')\n";
}

// Empty when numpy, pandas and matplotlib import, else why not. One interpreter, asked once
// per test process: each start-up costs a second on a loaded machine.
inline const std::string& missingModules() {
  static const std::string why = [] {
    const std::string cmd =
        "'" + python::interpreter() + "' -c 'import numpy, pandas, matplotlib' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return std::string();
    return python::interpreter() +
           " cannot import numpy, pandas or matplotlib (Debian: apt-get install python3-numpy "
           "python3-pandas python3-matplotlib)";
  }();
  return why;
}

}  // namespace shearlab::figures

#define SHEARLAB_REQUIRE_FIGURES_PYTHON()                                    \
  do {                                                                       \
    const std::string& why_ = ::shearlab::figures::missingModules();         \
    if (!why_.empty()) {                                                     \
      if (::shearlab::python::underCi()) FAIL() << why_ << " under CI=true"; \
      GTEST_SKIP() << why_;                                                  \
    }                                                                        \
  } while (0)
