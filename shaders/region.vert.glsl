#version 330 core
// Handle regions (triangles all of whose corners share a marker role) drawn over the shaded
// surface with multiplicative blending: the surface keeps its shading and turns towards the
// role's colour. Only the region's triangles are drawn, so its cost follows the region's size.
layout(location = 0) in vec3 a_position;
layout(location = 3) in vec4 a_color;  // sRGB, the handle colour of the vertex

uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_tint_strength;  // 0 leaves the surface as it is, 1 multiplies it by the colour

out vec3 v_factor;

void main() {
  gl_Position = u_projection * (u_view * vec4(a_position, 1.0));
  v_factor = mix(vec3(1.0), a_color.rgb, u_tint_strength);
}
