#version 330 core
// Copies the cached backdrop (BackdropCache) into the frame, pixel for pixel. A draw rather
// than glBlitFramebuffer: llvmpipe runs a blit between its texture and a window's formats on
// the calling thread, a draw on its rasteriser threads.
uniform sampler2D u_backdrop;
out vec4 frag_color;

void main() { frag_color = texelFetch(u_backdrop, ivec2(gl_FragCoord.xy), 0); }
