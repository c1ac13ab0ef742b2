#version 330 core
// a ball: a pixel-space quad that bounds its outline; the fragment shader casts the rays
layout(location = 0) in vec2 aPos;  // px, u right, v down, top-left pixel centre at (0, 0)
uniform vec2 uSize;                 // image size, px
out vec2 vPix;
void main() {
  gl_Position = vec4((2.0 * aPos.x + 1.0) / uSize.x - 1.0, 1.0 - (2.0 * aPos.y + 1.0) / uSize.y,
                     0.0, 1.0);
  vPix = aPos;
}
