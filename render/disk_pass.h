// All disks in one instanced draw: a triangle per disk, the circle, a thin outline and a radial
// tick at angle theta (so rotation shows) are cut out in the fragment shader, antialiased.
#pragma once
#include <vector>

#include "periodic_images.h"
#include "shader_program.h"

namespace shearlab {

class DiskPass {
 public:
  DiskPass();  // needs a current GL >= 3.3 context
  ~DiskPass();
  DiskPass(const DiskPass&) = delete;
  DiskPass& operator=(const DiskPass&) = delete;

  void draw(const std::vector<DiskInstance>& disks, const WorldToClip& view);

 private:
  ShaderProgram program_;
  GLint uScale_, uOffset_, uPixel_;
  GLuint vao_ = 0, corners_ = 0, instances_ = 0;
};

}  // namespace shearlab
