// Regenerates the golden images, deliberately (tests never write them):
//   BUILD/tests/render/shearlab_render_goldens tests/render/data
// Look at every image before committing it: the golden test then holds the renderer to it.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "golden_scene.h"
#include "render/png_io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: shearlab_render_goldens OUTPUT_DIR   (normally tests/render/data)\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  if (!std::filesystem::is_directory(dir)) {
    std::fprintf(stderr, "shearlab_render_goldens: '%s' is not a folder\n", argv[1]);
    return 2;
  }
  try {
    for (const auto& c : shearlab::testing::goldenCases()) {
      const auto path = (dir / c.file).string();
      shearlab::writePng(path, shearlab::testing::renderGolden(c), 9);
      std::printf("wrote %s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shearlab_render_goldens: %s\n", e.what());
    return 1;
  }
  return 0;
}
