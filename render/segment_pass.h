// All line segments of a kind (contacts, arrows) in one instanced draw: a triangle per segment
// holding its rectangle, with its own width and colour, edges antialiased in the fragment shader
// (no glLineWidth, which core profiles cap at one pixel).
#pragma once
#include <vector>

#include "periodic_images.h"
#include "shader_program.h"

namespace shearlab {

class SegmentPass {
 public:
  SegmentPass();  // needs a current GL >= 3.3 context
  ~SegmentPass();
  SegmentPass(const SegmentPass&) = delete;
  SegmentPass& operator=(const SegmentPass&) = delete;

  void draw(const std::vector<SegmentInstance>& segments, const WorldToClip& view);

 private:
  ShaderProgram program_;
  GLint uScale_, uOffset_, uPixel_;
  GLuint vao_ = 0, corners_ = 0, instances_ = 0;
};

}  // namespace shearlab
