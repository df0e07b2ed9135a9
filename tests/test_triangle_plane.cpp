#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "triangle_plane.hpp"

namespace gridshadow {
namespace {

/// How far `plane` is from being `t`'s: the worst of |n| - 1, each vertex's distance from the
/// plane relative to its magnitude, and 1 where n is not the counter-clockwise normal.
double misfit(const Triangle& t, glm::vec4 plane) {
    const glm::dvec3 n(plane);
    const glm::dvec3 c = glm::cross(glm::dvec3(t[1]) - glm::dvec3(t[0]), glm::dvec3(t[2]) - glm::dvec3(t[0]));
    double worst = std::abs(glm::length(n) - 1.0);
    if (glm::dot(n, c) < 0.999 * glm::length(c)) worst = 1.0;
    for (const glm::vec3& v : t)
        worst = std::max(worst, std::abs(glm::dot(n, glm::dvec3(v)) - plane.w) / (glm::length(glm::dvec3(v)) + 1.0));
    return worst;
}

// The shading pass takes the visible point and normal from this texel alone: the normal must be
// the geometric one (orientation included: the facing rule flips it towards the eye itself) and
// every vertex must lie on the plane, at any offset from the origin.
TEST(TrianglePlane, UnitNormalThroughEveryVertex) {
    for (const glm::vec3 shift : {glm::vec3(0.0f), glm::vec3(1e4f, -3e3f, 7e2f), glm::vec3(-2.5e-3f)}) {
        const Triangle t{glm::vec3(0.1f, 0.2f, 0.3f) + shift, glm::vec3(1.3f, 0.1f, 0.2f) + shift,
                         glm::vec3(0.2f, 1.1f, 0.9f) + shift};
        const glm::vec4 p = triangle_plane(t);
        EXPECT_LT(misfit(t, p), 4e-7);
        // The audit bites: the reversed normal, an offset off by 1e-4 of the vertices' size, and
        // the float cross product without normalization all fail it.
        EXPECT_GT(misfit(t, -p), 0.5);
        EXPECT_GT(misfit(t, p + glm::vec4(0.0f, 0.0f, 0.0f, 1e-4f * (glm::length(t[0]) + 1.0f))), 5e-5);
        const glm::vec3 c = glm::cross(t[1] - t[0], t[2] - t[0]);
        EXPECT_GT(misfit(t, glm::vec4(c, glm::dot(c, t[0]))), 1e-2);
    }
    const glm::vec3 a(1.0f, 2.0f, 3.0f);
    EXPECT_EQ(triangle_plane(Triangle{a, a, a + glm::vec3(1.0f)}), glm::vec4(0.0f));
}

}  // namespace
}  // namespace gridshadow
