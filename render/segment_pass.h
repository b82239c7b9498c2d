// All line segments of a kind (contacts, arrows) in one draw call: a triangle per segment
// holding its rectangle, with its own width and colour, edges antialiased in the fragment shader
// (no glLineWidth, which core profiles cap at one pixel).
#pragma once
#include <vector>

#include "periodic_images.h"
#include "shader_program.h"
#include "triangle_batch.h"

namespace shearlab {

class SegmentPass {
 public:
  SegmentPass();  // needs a current GL >= 3.3 context
  ~SegmentPass() = default;
  SegmentPass(const SegmentPass&) = delete;
  SegmentPass& operator=(const SegmentPass&) = delete;

  void draw(const std::vector<SegmentInstance>& segments, const WorldToClip& view);

 private:
  ShaderProgram program_;
  WorldToClipUniforms view_;
  TriangleBatch<SegmentInstance> batch_;
};

}  // namespace shearlab
