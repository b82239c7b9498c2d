#include "png_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

namespace shearlab {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through longjmp by default; we turn them into exceptions at the
// setjmp points below, carrying libpng's message here.
struct PngError {
  std::string message;
};

void onError(png_structp png, png_const_charp message) {
  static_cast<PngError*>(png_get_error_ptr(png))->message = message;
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

}  // namespace

void writePng(const std::string& path, const RgbaImage& image, int compressionLevel) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * image.height * 4)
    throw std::runtime_error("cannot write '" + path + "': the image is empty or inconsistent");
  const std::string temporary = path + ".part";
  File file(std::fopen(temporary.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot write '" + temporary + "': " + std::strerror(errno));
  PngError error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot write '" + path + "': out of memory in libpng");
  }
  std::vector<png_bytep> rows(size_t(image.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    file.reset();
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + error.message);
  }
  png_init_io(png, file.get());
  png_set_compression_level(png, compressionLevel);
  // No row filters: for flat-coloured frames with antialiased edges this is both about twice
  // as fast and smaller than libpng's adaptive choice (measured in docs/rendering.md).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  for (int r = 0; r < image.height; ++r)
    rows[r] = const_cast<png_bytep>(&image.pixels[size_t(r) * image.width * 4]);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool flushed = std::fflush(file.get()) == 0;
  const bool closed = std::fclose(file.release()) == 0;
  if (!flushed || !closed) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + path + "' (disk full?)");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot rename '" + temporary + "' to '" + path + "': " + why);
  }
}

RgbaImage readPng(const std::string& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  PngError error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot read '" + path + "': out of memory in libpng");
  }
  RgbaImage image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot read '" + path + "': " + error.message);
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  png_set_expand(png);  // palette and low-bit grey -> 8-bit, tRNS -> alpha
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image = RgbaImage(int(png_get_image_width(png, info)), int(png_get_image_height(png, info)));
  rows.resize(size_t(image.height));
  for (int r = 0; r < image.height; ++r) rows[r] = &image.pixels[size_t(r) * image.width * 4];
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace shearlab
