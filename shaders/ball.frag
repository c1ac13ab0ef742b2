#version 330 core
// a shaded ball (diffuse key light, hemisphere ambient with the cloth's bounce, a sharp
// specular highlight, a little Fresnel rim) with markings on its body axes that turn with it:
// dots of three sizes on the x, y and z axes, the +x one a ring, so no turn of the ball other
// than a full one leaves the pattern unchanged and spin reads frame to frame
in vec3 vNormal;
in vec3 vWorld;
uniform mat3 uRot;      // orientation, body -> table
uniform vec4 uColour;   // base colour (sRGB) and opacity
uniform vec4 uMark;     // marking colour (sRGB), a = strength
uniform vec4 uEye;      // camera centre (w = 1) or direction towards the camera (w = 0)
uniform vec3 uLight;    // unit vector towards the key light
uniform vec3 uBounce;   // light reflected from the cloth (linear)
uniform float uOutline; // 1: a ghost (start or rest position): see-through with a solid rim
out vec4 fragColour;

vec3 toLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 toSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

// coverage of a disc of angular radius r (rad) around a body axis, from c = cos(angle to it)
float disc(float c, float r) {
  float w = max(fwidth(c), 1e-4);
  float k = cos(r);
  return smoothstep(k - w, k + w, c);
}

void main() {
  vec3 n = normalize(vNormal);
  vec3 nb = transpose(uRot) * n;  // the normal in the ball's body frame
  vec3 a = abs(nb);
  float mark = max(disc(a.x, 0.34) - (nb.x > 0.0 ? disc(a.x, 0.17) : 0.0),
                   max(disc(a.y, 0.27), disc(a.z, 0.21)));
  vec3 base = toLinear(mix(uColour.rgb, uMark.rgb, mark * uMark.a));

  vec3 V = normalize(uEye.xyz - vWorld * uEye.w);
  float diff = max(dot(n, uLight), 0.0);
  vec3 amb = mix(uBounce, vec3(1.0), 0.5 + 0.5 * n.z) * 0.30;
  vec3 H = normalize(uLight + V);
  float spec = pow(max(dot(n, H), 0.0), 90.0) * 0.65;
  float fres = pow(1.0 - max(dot(n, V), 0.0), 4.0) * 0.12;
  vec3 c = base * (amb + 0.80 * diff) + vec3(spec + fres);
  vec3 s = toSrgb(c);
  float alpha = uColour.a;
  if (uOutline > 0.0) {
    // a flat see-through disc with a rim of the ball's own colour, darkened
    float nv = dot(n, V);
    float w = max(fwidth(nv), 1e-4);
    float rim = 1.0 - smoothstep(0.5 - w, 0.5 + w, nv);
    s = mix(uColour.rgb, uColour.rgb * 0.55, rim);
    alpha = mix(uColour.a, 1.0, rim);
  }
  fragColour = vec4(s, alpha);
}
