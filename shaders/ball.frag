#version 330 core
// a shaded ivory ball (diffuse key light, hemisphere ambient with the cloth's bounce, a sharp
// specular highlight, a little Fresnel rim) with six dots on its body axes that turn with it
in vec3 vNormal;
in vec3 vWorld;
uniform mat3 uRot;      // orientation, body -> table
uniform vec4 uColour;   // base colour (sRGB) and opacity
uniform vec4 uMark;     // dot colour (sRGB), a = strength
uniform vec4 uEye;      // camera centre (w = 1) or direction towards the camera (w = 0)
uniform vec3 uLight;    // unit vector towards the key light
uniform vec3 uBounce;   // light reflected from the cloth (linear)
uniform float uDotCos;  // cosine of the dots' angular radius
uniform float uOutline; // 1: darken the rim (ghost balls)
out vec4 fragColour;

vec3 toLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 toSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

void main() {
  vec3 n = normalize(vNormal);
  vec3 nb = transpose(uRot) * n;
  vec3 a = abs(nb);
  float m = max(a.x, max(a.y, a.z));
  float w = max(fwidth(m), 1e-4);
  float dotMask = smoothstep(uDotCos - w, uDotCos + w, m) * uMark.a;
  vec3 base = toLinear(mix(uColour.rgb, uMark.rgb, dotMask));

  vec3 V = normalize(uEye.xyz - vWorld * uEye.w);
  float diff = max(dot(n, uLight), 0.0);
  vec3 amb = mix(uBounce, vec3(1.0), 0.5 + 0.5 * n.z) * 0.30;
  vec3 H = normalize(uLight + V);
  float spec = pow(max(dot(n, H), 0.0), 90.0) * 0.65;
  float fres = pow(1.0 - max(dot(n, V), 0.0), 4.0) * 0.12;
  vec3 c = base * (amb + 0.80 * diff) + vec3(spec + fres);
  vec3 s = toSrgb(c);
  if (uOutline > 0.0) {
    float rim = 1.0 - smoothstep(0.18, 0.42, dot(n, V));
    s = mix(s, vec3(0.12), rim * 0.85);
  }
  fragColour = vec4(s, uColour.a);
}
