#pragma once
// The visible triangle's plane and anchor, as the shading pass reads them (two RGBA32F texels per
// triangle of the packed `tris` array, scene_packing.cpp): its unit geometric normal and offset,
// and the vertex its plane is measured from with a bound on the stored normal's error, so a pass
// needs two fetches instead of three vertices for the pixel's visible point, normal and origin
// offset (surface_point.hpp, docs/design.md §2 C4). Computed once here, in double and rounded.

#include <glm/vec4.hpp>

#include "grid.hpp"

namespace gridshadow {

/// (n.xyz, w): n the unit normal of `t` (v0, v1, v2 counter-clockwise: cross(v1 - v0, v2 - v0)),
/// rounded to float component by component, w halfway between the vertices' extreme dot(n, v);
/// the plane is dot(n, x) = w. A triangle with no area (the loaders drop them) gets n = 0, w = 0.
[[nodiscard]] glm::vec4 triangle_plane(const Triangle& t);

/// How far `t` strays from its plane texel `plane` (triangle_plane): the largest |n . v - w| over
/// its vertices (the distance peaks at one), in double, rounded up.
[[nodiscard]] float plane_stray(const Triangle& t, glm::vec4 plane);

/// (a.xyz, nu): a the vertex of `t` nearest its farthest other vertex (the smallest largest
/// |x - a| over the triangle), from which a point's height above the plane is measured; nu an
/// upper bound on |n - n_exact| for triangle_plane's rounded n and the exact unit normal, so the
/// plane through a with normal n strays from the triangle by at most nu |x - a| at any x. nu is
/// 0 for an axis-aligned triangle but for the double normal's own rounding (about 2^-48), and at
/// most about 2^-24 (each component rounded to nearest).
[[nodiscard]] glm::vec4 triangle_anchor(const Triangle& t);

}  // namespace gridshadow
