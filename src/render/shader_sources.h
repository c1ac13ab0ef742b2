// The GLSL files of shaders/, embedded at build time by cmake/render.cmake.
#pragma once

namespace carom::render {
struct ShaderSource {
  const char* name;  // file name, e.g. "ball.frag"
  const char* text;
};
extern const ShaderSource kShaderSources[];
extern const int kShaderSourceCount;
}  // namespace carom::render
