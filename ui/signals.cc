#include "signals.h"

#include <csignal>

namespace shearlab {
namespace {
volatile std::sig_atomic_t gStop = 0;
extern "C" void onStopSignal(int sig) {
  gStop = sig;
}
}  // namespace

void installStopHandlers() {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

int stopSignal() {
  return gStop;
}

}  // namespace shearlab
