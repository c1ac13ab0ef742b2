#version 330 core
// pixel-space geometry: lines, markers, shadows, text, the background image
layout(location = 0) in vec2 aPos;     // px, u right, v down, top-left pixel centre at (0, 0)
layout(location = 1) in vec2 aUv;
layout(location = 2) in vec4 aColour;
layout(location = 3) in vec3 aDash;    // distance along the line, dash, gap (px)
layout(location = 4) in vec2 aEdge;    // distance from the middle of the shape, its half width (px)
uniform vec2 uSize;                    // image size, px
out vec2 vUv;
out vec4 vColour;
out vec3 vDash;
out vec2 vEdge;
void main() {
  gl_Position = vec4((2.0 * aPos.x + 1.0) / uSize.x - 1.0, 1.0 - (2.0 * aPos.y + 1.0) / uSize.y,
                     0.0, 1.0);
  vUv = aUv;
  vColour = aColour;
  vDash = aDash;
  vEdge = aEdge;
}
