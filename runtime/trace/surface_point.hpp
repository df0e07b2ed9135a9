#pragma once
// The pixel's surface point and its shadow ray's origin, as offset.glsl computes them (the CPU
// mirror: same float operations, in the same order, without contraction). The bound they keep,
// and why (docs/design.md §2 C4): a point p near the plane of triangle t is moved onto the plane
// through t's anchor vertex a with the stored normal n (one Newton step whose residual
// n . (p - a) is computed without rounding error of its own), so the point q it gives is off the
// exact plane by at most 0.87 ulp(M) (its coordinates' rounding) plus the stored normal's tilt,
// e = nu |q - a| (triangle_anchor); the origin q + (kOffsetUlps ulp(M) + e) n is then strictly
// on the visible side, at most 3.74 ulp(M) + 2 e above the exact plane. M is max|q| + e, widened
// by 2^-20 so it bounds the origin's coordinates too.

#include <string>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace gridshadow {

/// The offset in ulps of M: more than the 2 x 0.87 ulp(M) that rounding q and the origin may
/// each cost across the plane (|n|_1 <= sqrt 3 times half an ulp), with room for a p up to 1/16
/// of its magnitude off the plane (the Newton step's own error is about 4 u |n . (p - a)|).
inline constexpr int kOffsetUlps = 2;

/// #define lines carrying the offset constants to GLSL.
[[nodiscard]] std::string glsl_offset_defines();

/// n . (p - a), exact but for the final rounding and terms of order u^2 |p - a|: p - a split
/// into a float and its error (TwoSum), each product by Dekker's algorithm, the three sums
/// compensated. The float p - a alone would cost up to 4 u |p - a|, ulps of S on a large
/// triangle.
[[nodiscard]] float plane_residual(glm::vec3 p, glm::vec3 n, glm::vec3 a);

/// p moved onto the plane through `anchor`'s vertex with `plane`'s normal (triangle_plane,
/// triangle_anchor): p - plane_residual(p, n, a) n.
[[nodiscard]] glm::vec3 project_to_plane(glm::vec3 p, glm::vec4 plane, glm::vec4 anchor);

/// How far the stored normal's plane through the anchor may stray from the exact plane at q:
/// nu |q - a|, rounded up generously (the length's own rounding).
[[nodiscard]] float plane_tilt(glm::vec3 q, glm::vec4 anchor);

/// The shadow ray's origin for the projected point q, `n` the stored unit normal turned towards
/// the visible side and `tilt` plane_tilt(q, anchor): q + (kOffsetUlps ulp(M) + tilt) n with
/// M = (max|q_i| + tilt)(1 + 2^-20). Scales with the coordinates like Waechter & Binder's (2019,
/// "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems ch. 6) ulps, but
/// as one scalar along the normal sized by the point's own error bound, so a contact shadow
/// moves by no more than that.
[[nodiscard]] glm::vec3 offset_ray_origin(glm::vec3 q, glm::vec3 n, float tilt);

/// The float spacing at m >= 0: the power of two of its exponent times 2^-23 (0 for 0 and
/// denormals), as offset.glsl's gs_ulp.
[[nodiscard]] float exponent_ulp(float m);

}  // namespace gridshadow
