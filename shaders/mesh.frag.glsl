#version 330 core
// Studio lighting in view space (the rig turns with the camera, as in most model viewers):
// a warm key light from the upper left, a cool fill from the right, a rim light from behind,
// and a sky/ground hemisphere ambient. Back faces get their own colour so open meshes read
// clearly. Lighting is computed in linear space and written as sRGB.
// With DIRECT defined (mesh.vert.glsl straight in, no geometry stage) there is no face normal
// and no wireframe: smooth shading only, with fewer varyings and no branches on them.
in FragmentData {
  vec3 view_position;
  vec3 view_normal;
  float scalar;
#ifndef DIRECT
  noperspective vec3 edge_distance;
  flat vec3 face_normal;
#endif
} f_in;

uniform int u_flat_shading;
uniform int u_wireframe;
uniform float u_wire_width;     // pixels
uniform vec4 u_wire_color;      // sRGB + opacity
uniform vec3 u_front_color;     // sRGB
uniform vec3 u_back_color;      // sRGB
uniform int u_use_scalar;
uniform vec3 u_colormap[8];     // sRGB keys at equal spacing
uniform int u_colormap_size;

out vec4 frag_color;

vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 to_srgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

vec3 colormap(float t) {
  float x = clamp(t, 0.0, 1.0) * float(u_colormap_size - 1);
  int i = min(int(floor(x)), u_colormap_size - 2);
  return mix(u_colormap[i], u_colormap[i + 1], x - float(i));
}

// Wrapped diffuse: softer terminator than Lambert, like a slightly translucent clay.
float wrap_diffuse(vec3 n, vec3 l, float w) { return max((dot(n, l) + w) / (1.0 + w), 0.0); }

void main() {
  vec3 v = normalize(-f_in.view_position);
#ifdef DIRECT
  // A vertex without a normal (no incident area) faces the viewer.
  vec3 n = dot(f_in.view_normal, f_in.view_normal) > 1e-12 ? normalize(f_in.view_normal) : v;
#else
  vec3 n = f_in.face_normal;
  if (u_flat_shading == 0 && dot(f_in.view_normal, f_in.view_normal) > 1e-12) n = normalize(f_in.view_normal);
#endif
  bool front = gl_FrontFacing;
  if (!front) n = -n;
  // Interpolated normals can point away near silhouettes; bend them back towards the viewer.
  float nv = dot(n, v);
  if (nv < 0.0) n = normalize(n - nv * v * 1.01);
  nv = max(dot(n, v), 0.0);

  vec3 base_srgb = u_use_scalar != 0 ? colormap(f_in.scalar) : u_front_color;
  if (!front) base_srgb = u_use_scalar != 0 ? base_srgb * 0.55 : u_back_color;
  vec3 albedo = to_linear(base_srgb);

  const vec3 key_dir = normalize(vec3(-0.45, 0.65, 0.62));
  const vec3 fill_dir = normalize(vec3(0.75, 0.05, 0.45));
  const vec3 rim_dir = normalize(vec3(0.2, 0.35, -0.9));
  const vec3 key_color = vec3(1.00, 0.95, 0.88) * 0.95;
  const vec3 fill_color = vec3(0.75, 0.85, 1.00) * 0.30;
  const vec3 rim_color = vec3(1.00, 1.00, 1.00) * 0.55;
  const vec3 sky = vec3(0.24, 0.27, 0.33);
  const vec3 ground = vec3(0.08, 0.07, 0.07);

  vec3 diffuse = key_color * wrap_diffuse(n, key_dir, 0.15) + fill_color * wrap_diffuse(n, fill_dir, 0.3);
  vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.y);
  vec3 h = normalize(key_dir + v);
  float specular = pow(max(dot(n, h), 0.0), 48.0) * 0.22 * (front ? 1.0 : 0.3);
  float fresnel = pow(1.0 - nv, 4.0);
  vec3 rim = rim_color * fresnel * max(dot(n, rim_dir) + 0.4, 0.0);

  vec3 color = albedo * (diffuse + ambient) + key_color * specular + rim * albedo;
  // Darken towards the silhouette so outlines read against any background.
  color *= mix(0.35, 1.0, smoothstep(0.0, 0.4, nv));

  vec3 srgb = to_srgb(color);
#ifndef DIRECT
  if (u_wireframe != 0) {
    float d = min(f_in.edge_distance.x, min(f_in.edge_distance.y, f_in.edge_distance.z));
    float line = 1.0 - smoothstep(0.5 * u_wire_width - 0.5, 0.5 * u_wire_width + 0.5, d);
    srgb = mix(srgb, u_wire_color.rgb, line * u_wire_color.a);
  }
#endif
  frag_color = vec4(srgb, 1.0);
}
