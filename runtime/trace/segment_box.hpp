#pragma once
// The slab test of a segment against a box, shared by the BVH peer's walk and the grid's list
// clusters (shaders/box.glsl mirrors it float for float): conservative, so a segment that meets a
// box in exact arithmetic meets it in float too.

#include <string>

#include <glm/vec3.hpp>

namespace gridshadow {

/// t_out is scaled by this before it is compared with t_in: 1 + 2^-20 (16 u, u = 2^-24). Each t
/// is three roundings from exact (reciprocal, difference, product): within 3 u where division
/// is correctly rounded, so 1 + 2 gamma_3 ~ 1 + 6 u suffices there (Ize 2013, "Robust BVH Ray
/// Traversal"; pbrt's Bounds3::IntersectP); 16 u also covers a reciprocal off by 3 ulps (a GPU's
/// division: docs/design.md §2 C6), whose t are within 8 u.
inline constexpr float kBoxFarScale = 0x1.00001p0f;

/// The reciprocal the box test takes: zero components as +-1e-30 first (never 0 or inf), a zero's
/// sign taken as positive, as GLSL's comparison does.
[[nodiscard]] glm::vec3 box_inverse(glm::vec3 dir);

/// Whether o + t dir, t in [0, t_max], meets the box [lo, hi] (inv = box_inverse(dir)), and the t
/// where it enters. An axis the ray does not move along is inside the slab for every t where o is.
[[nodiscard]] bool segment_meets_box(glm::vec3 lo, glm::vec3 hi, glm::vec3 o, glm::vec3 inv, float t_max, float* t_in);

/// #define lines carrying the test's constants to GLSL.
[[nodiscard]] std::string glsl_box_defines();

}  // namespace gridshadow
