#pragma once
// The visible triangle's plane, as the shading pass reads it (one RGBA32F texel per triangle of
// the packed `tris` array, scene_packing.cpp): its unit geometric normal and offset, so a pass
// needs one fetch instead of three vertices for the pixel's visible point and normal. Computed
// once here, in double and rounded; offset_floor() (cpu_traverse.hpp) bounds how far it strays
// from its triangle.

#include <glm/vec4.hpp>

#include "grid.hpp"

namespace gridshadow {

/// (n.xyz, w): n the unit normal of `t` (v0, v1, v2 counter-clockwise: cross(v1 - v0, v2 - v0)),
/// w halfway between the vertices' extreme dot(n, v) (v0's exactly, but for n's rounding); the
/// plane is dot(n, x) = w. A triangle with no area (the loaders drop them)
/// gets n = 0, w = 0.
[[nodiscard]] glm::vec4 triangle_plane(const Triangle& t);

}  // namespace gridshadow
