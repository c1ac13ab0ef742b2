#version 330 core
in vec2 vUv;
in vec4 vColour;
in vec3 vDash;
uniform int uMode;          // 0: colour, 1: colour x coverage texture (text), 2: RGB texture
uniform sampler2D uTex;
out vec4 fragColour;
void main() {
  if (vDash.y > 0.0 && mod(vDash.x, vDash.y + vDash.z) > vDash.y) discard;
  vec4 c = vColour;
  if (uMode == 1) c.a *= texture(uTex, vUv).r;
  else if (uMode == 2) c = vec4(texture(uTex, vUv).rgb, 1.0) * vColour;
  fragColour = c;
}
