#version 330 core
// a ball: the unit sphere scaled to radius R at the ball centre
layout(location = 0) in vec3 aPos;
uniform mat4 uClip;
uniform vec3 uCentre;   // m
uniform float uRadius;  // m
out vec3 vNormal;
out vec3 vWorld;
void main() {
  vWorld = uCentre + uRadius * aPos;
  vNormal = aPos;
  gl_Position = uClip * vec4(vWorld, 1.0);
}
