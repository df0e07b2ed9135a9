// Positions are already in clip space; the test draws a few fixed triangles.
layout(location = 0) in vec2 position;

void main() { gl_Position = vec4(position, 0.0, 1.0); }
