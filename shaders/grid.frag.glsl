#version 330 core
// An infinite ground grid on the plane dot(up, x) = u_height, ray-cast per pixel, fading with
// distance and at grazing angles. (The contact shadow is its own pass: shadow.*.glsl.)
in vec2 v_ndc;
uniform mat4 u_inverse_view_projection;
uniform vec3 u_up;
uniform vec3 u_axis_u;         // two unit axes spanning the plane
uniform vec3 u_axis_v;
uniform float u_height;
uniform float u_spacing;       // minor line spacing (world units); major lines every 10
uniform vec3 u_center;         // fade centre, on the plane
uniform float u_fade_radius;
uniform vec3 u_line_color;     // sRGB
out vec4 frag_color;

float grid_lines(vec2 c, float width) {
  vec2 d = fwidth(c);
  vec2 g = abs(fract(c - 0.5) - 0.5) / max(d, vec2(1e-6));
  return 1.0 - clamp(min(g.x, g.y) - 0.5 * width + 0.5, 0.0, 1.0);
}

void main() {
  vec4 near_h = u_inverse_view_projection * vec4(v_ndc, -1.0, 1.0);
  vec4 far_h = u_inverse_view_projection * vec4(v_ndc, 1.0, 1.0);
  vec3 origin = near_h.xyz / near_h.w;
  vec3 dir = far_h.xyz / far_h.w - origin;
  float denom = dot(dir, u_up);
  if (abs(denom) < 1e-12) discard;
  float t = (u_height - dot(origin, u_up)) / denom;
  if (t <= 0.0 || t > 1.0) discard;
  vec3 hit = origin + t * dir;

  vec2 c = vec2(dot(hit, u_axis_u), dot(hit, u_axis_v));
  float minor = grid_lines(c / u_spacing, 1.0);
  float major = grid_lines(c / (10.0 * u_spacing), 1.5);
  float fade = 1.0 - smoothstep(0.15 * u_fade_radius, u_fade_radius, length(hit - u_center));
  float grazing = smoothstep(0.02, 0.25, abs(denom) / length(dir));
  float lines = max(minor * 0.18, major * 0.5) * fade * grazing;

  float alpha = clamp(lines * 0.55, 0.0, 1.0);
  if (alpha <= 0.002) discard;
  frag_color = vec4(u_line_color, alpha);
}
