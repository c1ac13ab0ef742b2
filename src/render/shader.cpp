#include "render/shader.h"

#include <stdexcept>
#include <vector>

#include "render/shader_sources.h"

namespace carom::render {
namespace {
const char* sourceOf(const std::string& file) {
  for (int i = 0; i < kShaderSourceCount; ++i)
    if (file == kShaderSources[i].name) return kShaderSources[i].text;
  throw std::runtime_error("shader " + file + " is not embedded (see cmake/render.cmake)");
}

GLuint compile(GLenum type, const std::string& file) {
  const char* src = sourceOf(file);
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(len) + 1);
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw std::runtime_error("shaders/" + file + ": " + log.data());
  }
  return s;
}
}  // namespace

GLuint buildProgram(const std::string& name) {
  GLuint vs = compile(GL_VERTEX_SHADER, name + ".vert");
  GLuint fs = compile(GL_FRAGMENT_SHADER, name + ".frag");
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(len) + 1);
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw std::runtime_error("shaders/" + name + ".{vert,frag}: link: " + log.data());
  }
  return p;
}

}  // namespace carom::render
