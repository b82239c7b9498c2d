// PNG files through libpng: RGBA 8-bit. Writes go to a temporary file renamed into place, so a
// reader (a movie encoder watching the folder) never sees half a frame.
#pragma once
#include <string>

#include "image.h"

namespace shearlab {

// zlib level 1 and no row filters: the fastest encoding, and frames are written at video rate.
// Throws std::runtime_error naming the file on any failure.
void writePng(const std::string& path, const RgbaImage& image, int compressionLevel = 1);
// Any PNG libpng reads (palette, grey, 16-bit are converted to RGBA 8-bit).
RgbaImage readPng(const std::string& path);

}  // namespace shearlab
