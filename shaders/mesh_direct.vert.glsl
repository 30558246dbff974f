#version 330 core
// The surface without the geometry stage, for smooth shading without wireframe (the common
// case): a software rasteriser (llvmpipe) runs geometry shaders slowly, and neither the face
// normal nor the edge distances are needed then. Feeds mesh.frag.glsl's FragmentData directly.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_scalar;

uniform mat4 u_view;
uniform mat4 u_projection;

out FragmentData {
  vec3 view_position;
  vec3 view_normal;
  float scalar;
  noperspective vec3 edge_distance;
  flat vec3 face_normal;
} v_out;

void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_out.view_position = p.xyz;
  v_out.view_normal = mat3(u_view) * a_normal;  // the view is rigid: no inverse-transpose needed
  v_out.scalar = a_scalar;
  v_out.edge_distance = vec3(1e6);  // no wireframe on this path
  // Only used for vertices without a normal (no incident area): face the viewer.
  v_out.face_normal = length(p.xyz) > 0.0 ? normalize(-p.xyz) : vec3(0.0, 0.0, 1.0);
  gl_Position = u_projection * p;
}
