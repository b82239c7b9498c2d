// SIGINT / SIGTERM become a flag the run loop polls between steps, so an interrupted run
// finishes its step, writes a checkpoint and flushes its log before exiting.
#pragma once

namespace shearlab {

void installStopHandlers();
// 0 while running, else the signal number that asked us to stop.
int stopSignal();

}  // namespace shearlab
