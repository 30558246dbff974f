#version 330 core
in vec3 v_factor;
out vec4 frag_color;

void main() { frag_color = vec4(v_factor, 1.0); }  // multiplied into the surface by the blend
