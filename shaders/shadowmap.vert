#version 400 core
// shadowmap.vert: casters seen from the light, for the conventional shadow-map method.
layout(location = 0) in vec3 a_position;
uniform mat4 u_light_clip_from_world;
void main() { gl_Position = u_light_clip_from_world * vec4(a_position, 1.0); }
