#version 330 core
// A soft Gaussian blob, blended over the backdrop.
in vec2 v_q;
out vec4 frag_color;

void main() {
  float shadow = 0.45 * exp(-2.0 * dot(v_q, v_q));
  if (shadow <= 0.002) discard;
  frag_color = vec4(0.0, 0.0, 0.0, shadow);
}
