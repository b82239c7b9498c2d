// Names of numbered PNG frames in a folder, shared by the headless writer and the window's
// recorder (which must not link the off-screen library).
#pragma once
#include <cstdint>
#include <string>

namespace shearlab {

// DIR/frame_000042.png
std::string framePath(const std::string& framesDir, int64_t index);
// 1 + the largest index of DIR/frame_NNNNNN.png (0 when none), so resumed runs continue.
int64_t nextFrameIndex(const std::string& framesDir);

}  // namespace shearlab
