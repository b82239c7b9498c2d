// One triangle per item (a disk, a contact segment), all drawn in one glDrawArrays call from a
// vertex array that repeats the item at each of the triangle's three corners.
//
// Not an instanced draw: llvmpipe runs its vertex stage once per instance, a fixed cost per
// item; with plain vertices it shades them in SIMD batches, which halved the submitting
// thread's time per frame at 20,000 disks (docs/rendering.md).
//
// The vertex shader sees the corner (in the item's own frame) at location 0 and the item's
// fields at the locations given to attribute().
#pragma once
#include <cstddef>
#include <vector>

#include "gl_api.h"

namespace shearlab {

template <class Item>
class TriangleBatch {
 public:
  // `corners`: x, y of the three corners. Needs a current GL >= 3.3 context.
  explicit TriangleBatch(const float (&corners)[6]) {
    for (int k = 0; k < 6; ++k) corners_[k] = corners[k];
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &buffer_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    unbind();
  }
  ~TriangleBatch() {
    glDeleteBuffers(1, &buffer_);
    glDeleteVertexArrays(1, &vao_);
  }
  TriangleBatch(const TriangleBatch&) = delete;
  TriangleBatch& operator=(const TriangleBatch&) = delete;

  // A field of Item at byte `offsetInItem`, `count` components of `type`.
  void attribute(GLuint location, GLint count, GLenum type, GLboolean normalized,
                 size_t offsetInItem) {
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, count, type, normalized, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, item) + offsetInItem));
    unbind();
  }

  // Draws with whatever program and uniforms are current.
  void draw(const std::vector<Item>& items) {
    if (items.empty()) return;
    vertices_.resize(3 * items.size());
    for (size_t i = 0; i < items.size(); ++i)
      for (int k = 0; k < 3; ++k)
        vertices_[3 * i + k] = {corners_[2 * k], corners_[2 * k + 1], items[i]};
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices_.size() * sizeof(Vertex)), vertices_.data(),
                 GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices_.size()));
    unbind();
  }

 private:
  struct Vertex {
    float cornerX, cornerY;
    Item item;
  };
  static void unbind() {
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

  float corners_[6];
  GLuint vao_ = 0, buffer_ = 0;
  std::vector<Vertex> vertices_;  // kept between frames: no allocation per frame
};

}  // namespace shearlab
