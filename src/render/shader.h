// Shader programs from the embedded GLSL sources; a compile log always names the file.
#pragma once
#include <string>

#include "render/gl.h"

namespace carom::render {

// Compiles and links `name`.vert and `name`.frag; throws std::runtime_error with the log.
GLuint buildProgram(const std::string& name);

}  // namespace carom::render
