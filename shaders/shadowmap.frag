#version 400 core
// shadowmap.frag: depth only.
void main() {}
