#version 330 core
// A ball, ray-cast: the ray through each pixel meets the exact sphere, so the outline is the
// true projection of the ball for any camera, and its edge is anti-aliased from the ray's
// distance to the centre. Shading: diffuse key light, hemisphere ambient with the cloth's
// bounce, a sharp specular highlight, a little Fresnel rim. Markings on the body axes turn with
// the ball: dots of three sizes on the x, y and z axes, the +x and +y ones rings, so no turn
// other than a full one leaves the pattern unchanged and spin reads frame to frame.
in vec2 vPix;
uniform vec4 uP0;       // rows of the camera's 3 x 4 projection (table frame, m -> px)
uniform vec4 uP1;
uniform vec4 uP2;
uniform vec3 uCentre;   // ball centre, m
uniform float uRadius;  // m
uniform mat3 uRot;      // orientation, body -> table
uniform vec4 uColour;   // base colour (sRGB) and opacity
uniform vec4 uMark;     // marking colour (sRGB), a = strength
uniform vec3 uLight;    // unit vector towards the key light
uniform vec3 uBounce;   // light reflected from the cloth (linear)
uniform float uOutline; // 1: a ghost (rest position): see-through with a solid rim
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
  // the ray of pixel (u, v): the line where the planes (P0 - u P2) X = 0 and (P1 - v P2) X = 0
  // meet, for perspective and parallel cameras alike; followed downwards, away from the camera
  vec4 r0 = uP0 - vPix.x * uP2, r1 = uP1 - vPix.y * uP2;
  vec3 d = normalize(cross(r0.xyz, r1.xyz));
  if (d.z > 0.0) d = -d;
  // its point at the height of the ball centre
  mat3 A = transpose(mat3(r0.xyz, r1.xyz, vec3(0.0, 0.0, 1.0)));
  vec3 o = inverse(A) * vec3(-r0.w, -r1.w, uCentre.z);
  vec3 oc = o - uCentre;
  float a = dot(d, d), b = dot(d, oc);
  // distance of the ray from the centre, and its change per pixel
  float dist = sqrt(max(dot(oc, oc) - b * b / a, 0.0));
  float px = max(fwidth(dist), 1e-7);
  float cover = clamp((uRadius - dist) / px + 0.5, 0.0, 1.0);
  if (cover <= 0.0) discard;
  // the nearer intersection (the outline itself for rays that only graze it)
  float disc2 = max(b * b - a * (dot(oc, oc) - uRadius * uRadius), 0.0);
  float t = (-b - sqrt(disc2)) / a;
  vec3 n = normalize(o + t * d - uCentre);

  vec3 nb = transpose(uRot) * n;  // the normal in the ball's body frame
  vec3 ab = abs(nb);
  float mark = max(disc(ab.x, 0.34) - (nb.x > 0.0 ? disc(ab.x, 0.17) : 0.0),
                   max(disc(ab.y, 0.28) - (nb.y > 0.0 ? disc(ab.y, 0.13) : 0.0),
                       disc(ab.z, 0.21)));
  vec3 base = toLinear(mix(uColour.rgb, uMark.rgb, mark * uMark.a));

  vec3 V = -normalize(d);
  float diff = max(dot(n, uLight), 0.0);
  vec3 amb = mix(uBounce, vec3(1.0), 0.5 + 0.5 * n.z) * 0.30;
  vec3 H = normalize(uLight + V);
  float spec = pow(max(dot(n, H), 0.0), 90.0) * 0.65;
  float fres = pow(1.0 - max(dot(n, V), 0.0), 4.0) * 0.12;
  vec3 c = base * (amb + 0.80 * diff) + vec3(spec + fres);
  vec3 s = toSrgb(c);
  float alpha = uColour.a;
  if (uOutline > 0.0) {
    // a flat see-through disc inside a rim of the ball's own colour, darkened
    float rim = smoothstep(0.84 * uRadius - px, 0.84 * uRadius + px, dist);
    s = mix(uColour.rgb, uColour.rgb * 0.55, rim);
    alpha = mix(uColour.a, 1.0, rim);
  }
  fragColour = vec4(s, alpha * cover);
}
