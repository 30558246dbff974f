#version 330 core
// The surface's vertex stage. Two programs share it:
//  - with the geometry stage (mesh.geom.glsl), which adds face normals and edge distances for
//    flat shading and the wireframe;
//  - with DIRECT defined, straight into mesh.frag.glsl for smooth shading without wireframe
//    (the common case): a software rasteriser (llvmpipe) runs geometry shaders slowly, and
//    every varying it does not need costs interpolation per pixel.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_scalar;

uniform mat4 u_view;
uniform mat4 u_projection;

#ifdef DIRECT
out FragmentData {
#else
out VertexData {
#endif
  vec3 view_position;
  vec3 view_normal;
  float scalar;
} v_out;

void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_out.view_position = p.xyz;
  v_out.view_normal = mat3(u_view) * a_normal;  // the view is rigid: no inverse-transpose needed
  v_out.scalar = a_scalar;
  gl_Position = u_projection * p;
}
