#version 330 core
// The contact shadow's quad on the ground plane: centre ± 2.5 radii along the plane's axes
// (the Gaussian is below 1e-5 there), from gl_VertexID alone. Drawn every frame over the
// cached backdrop, so the shadow follows the posed mesh without redrawing the grid.
uniform mat4 u_view_projection;
uniform vec3 u_shadow_center;  // on the plane
uniform vec3 u_axis_u;         // unit axes spanning the plane
uniform vec3 u_axis_v;
uniform vec2 u_shadow_radii;   // along u_axis_u, u_axis_v
out vec2 v_q;                  // position in units of the radii

void main() {
  // Two triangles: corners (-1,-1) (1,-1) (1,1), (-1,-1) (1,1) (-1,1).
  const vec2 corners[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  v_q = 2.5 * corners[gl_VertexID];
  vec3 p = u_shadow_center + v_q.x * u_shadow_radii.x * u_axis_u + v_q.y * u_shadow_radii.y * u_axis_v;
  gl_Position = u_view_projection * vec4(p, 1.0);
}
