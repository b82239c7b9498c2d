#pragma once

namespace shearlab {
#ifdef SHEARLAB_VERSION
inline constexpr const char* kVersion = SHEARLAB_VERSION;
#else
inline constexpr const char* kVersion = "unknown";
#endif
}  // namespace shearlab
