#version 330 core
// table geometry (cloth, cushions, rails, diamonds) in the table frame, m
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColour;
uniform mat4 uClip;  // table frame -> clip space (from the camera's 3 x 4 projection)
out vec3 vNormal;
out vec4 vColour;
void main() {
  gl_Position = uClip * vec4(aPos, 1.0);
  vNormal = aNormal;
  vColour = aColour;
}
