// All disks in one draw call: a triangle per disk, the circle, a thin outline and a radial
// tick at angle theta (so rotation shows; optional) are cut out in the fragment shader,
// antialiased.
#pragma once
#include <vector>

#include "periodic_images.h"
#include "shader_program.h"
#include "triangle_batch.h"

namespace shearlab {

class DiskPass {
 public:
  DiskPass();  // needs a current GL >= 3.3 context
  ~DiskPass() = default;
  DiskPass(const DiskPass&) = delete;
  DiskPass& operator=(const DiskPass&) = delete;

  void draw(const std::vector<DiskInstance>& disks, const WorldToClip& view,
            bool rotationMarks = true);

 private:
  ShaderProgram program_;
  WorldToClipUniforms view_;
  GLint marks_;
  TriangleBatch<DiskInstance> batch_;
};

}  // namespace shearlab
