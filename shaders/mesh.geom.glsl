#version 330 core
// Per triangle: the face normal (flat shading, and the fallback for vertices without a
// normal) and each corner's distance in pixels to the opposite edge, for a wireframe of
// constant screen width (Bærentzen et al., "Single-pass Wireframe Rendering", 2006).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
  vec3 view_position;
  vec3 view_normal;
  float scalar;
} v_in[];

out FragmentData {
  vec3 view_position;
  vec3 view_normal;
  float scalar;
  noperspective vec3 edge_distance;
  flat vec3 face_normal;
} g_out;

uniform vec2 u_viewport_size;

void main() {
  vec2 s[3];
  bool in_front = true;
  for (int i = 0; i < 3; ++i) {
    vec4 c = gl_in[i].gl_Position;
    in_front = in_front && c.w > 0.0;
    s[i] = (c.xy / max(c.w, 1e-9) * 0.5 + 0.5) * u_viewport_size;
  }
  vec2 e0 = s[2] - s[1], e1 = s[2] - s[0], e2 = s[1] - s[0];
  float area2 = abs(e1.x * e2.y - e1.y * e2.x);
  vec3 h = vec3(area2 / max(length(e0), 1e-6), area2 / max(length(e1), 1e-6), area2 / max(length(e2), 1e-6));
  if (!in_front) h = vec3(1e6);  // screen distances are meaningless across the eye plane

  vec3 n = cross(v_in[1].view_position - v_in[0].view_position, v_in[2].view_position - v_in[0].view_position);
  float len = length(n);
  vec3 face = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);

  for (int i = 0; i < 3; ++i) {
    g_out.view_position = v_in[i].view_position;
    g_out.view_normal = v_in[i].view_normal;
    g_out.scalar = v_in[i].scalar;
    g_out.edge_distance = vec3(i == 0 ? h.x : 0.0, i == 1 ? h.y : 0.0, i == 2 ? h.z : 0.0);
    g_out.face_normal = face;
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
