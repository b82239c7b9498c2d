#include "shader_program.h"

#include <stdexcept>
#include <vector>

namespace shearlab {
namespace {

std::string infoLog(GLuint object, bool isProgram) {
  GLint length = 0;
  isProgram ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length)
            : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(size_t(length) + 1, '\0');
  isProgram ? glGetProgramInfoLog(object, length, nullptr, log.data())
            : glGetShaderInfoLog(object, length, nullptr, log.data());
  return log.data();
}

GLuint compile(const std::string& what, GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(shader, false);
    glDeleteShader(shader);
    throw std::runtime_error("cannot compile the " + what +
                             (type == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                             " shader: " + log);
  }
  return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const char* what, const char* vertexSource, const char* fragmentSource)
    : what_(what) {
  const GLuint vs = compile(what_, GL_VERTEX_SHADER, vertexSource);
  GLuint fs = 0;
  try {
    fs = compile(what_, GL_FRAGMENT_SHADER, fragmentSource);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(id_, true);
    glDeleteProgram(id_);
    throw std::runtime_error("cannot link the " + what_ + " shader program: " + log);
  }
}

ShaderProgram::~ShaderProgram() {
  glDeleteProgram(id_);
}

GLint ShaderProgram::uniform(const char* name) const {
  const GLint location = glGetUniformLocation(id_, name);
  if (location < 0)
    throw std::runtime_error("the " + what_ + " shader has no uniform '" + name + "'");
  return location;
}

WorldToClipUniforms::WorldToClipUniforms(const ShaderProgram& program)
    : scale_(program.uniform("uScale")),
      offset_(program.uniform("uOffset")),
      pixel_(program.uniform("uPixel")) {}

void WorldToClipUniforms::set(const WorldToClip& view) const {
  glUniform2f(scale_, view.scaleX, view.scaleY);
  glUniform2f(offset_, view.offsetX, view.offsetY);
  glUniform1f(pixel_, view.unitsPerPixel);
}

}  // namespace shearlab
