#version 330 core
// one key light from above; upward-facing surfaces keep exactly their colour
in vec3 vNormal;
in vec4 vColour;
uniform vec3 uLight;     // unit vector towards the light
uniform float uAmbient;  // share of light that does not depend on the normal
out vec4 fragColour;
void main() {
  vec3 n = normalize(vNormal);
  float d = min(max(dot(n, uLight), 0.0) / uLight.z, 1.1);
  fragColour = vec4(vColour.rgb * (uAmbient + (1.0 - uAmbient) * d), vColour.a);
}
