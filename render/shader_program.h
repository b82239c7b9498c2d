// A linked GLSL program; compile and link errors become exceptions with the driver's log.
#pragma once
#include <string>

#include "gl_api.h"

namespace shearlab {

class ShaderProgram {
 public:
  // `what` names the program in error messages.
  ShaderProgram(const char* what, const char* vertexSource, const char* fragmentSource);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  GLuint id() const { return id_; }
  GLint uniform(const char* name) const;

 private:
  std::string what_;
  GLuint id_ = 0;
};

// Maps length units to clip space: clip = world * scale + offset.
struct WorldToClip {
  float scaleX = 1, scaleY = 1, offsetX = 0, offsetY = 0;
  float unitsPerPixel = 1;  // for antialiasing edges one pixel wide
};

// The uniforms of a program that draws in world units: vec2 uScale, uOffset; float uPixel.
class WorldToClipUniforms {
 public:
  explicit WorldToClipUniforms(const ShaderProgram& program);
  void set(const WorldToClip& view) const;  // into the program in use

 private:
  GLint scale_, offset_, pixel_;
};

}  // namespace shearlab
