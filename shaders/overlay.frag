#version 330 core
// Coverage is analytic: shapes are drawn one pixel wider than they are, and the distance from
// their middle (vEdge.x, against the half width vEdge.y) fades the last pixel, as a box filter
// would. Dashes fade the same way along the line.
in vec2 vUv;
in vec4 vColour;
in vec3 vDash;
in vec2 vEdge;
uniform int uMode;          // 0: colour, 1: colour x coverage texture (text), 2: RGB texture
uniform sampler2D uTex;
out vec4 fragColour;
void main() {
  vec4 c = vColour;
  if (vEdge.y > 0.0) c.a *= clamp(vEdge.y + 0.5 - abs(vEdge.x), 0.0, 1.0);
  if (vDash.y > 0.0) {
    float ph = mod(vDash.x, vDash.y + vDash.z);
    c.a *= clamp(min(ph + 0.5, vDash.y + 0.5 - ph), 0.0, 1.0);
  }
  if (c.a <= 0.0) discard;
  if (uMode == 1) c.a *= texture(uTex, vUv).r;
  else if (uMode == 2) c = vec4(texture(uTex, vUv).rgb, 1.0) * vColour;
  fragColour = c;
}
