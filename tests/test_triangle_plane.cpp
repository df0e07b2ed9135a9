#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "triangle_plane.hpp"

namespace gridshadow {
namespace {

// The shading pass takes the visible point and normal from this texel alone: the normal must be
// the geometric one (orientation included: the facing rule flips it towards the eye itself) and
// every vertex must lie on the plane, at any offset from the origin.
TEST(TrianglePlane, UnitNormalThroughEveryVertex) {
    for (const glm::vec3 shift : {glm::vec3(0.0f), glm::vec3(1e4f, -3e3f, 7e2f), glm::vec3(-2.5e-3f)}) {
        const Triangle t{glm::vec3(0.1f, 0.2f, 0.3f) + shift, glm::vec3(1.3f, 0.1f, 0.2f) + shift,
                         glm::vec3(0.2f, 1.1f, 0.9f) + shift};
        const glm::vec4 p = triangle_plane(t);
        const glm::dvec3 n(p);
        EXPECT_NEAR(glm::length(n), 1.0, 1e-7);
        const glm::dvec3 c = glm::cross(glm::dvec3(t[1]) - glm::dvec3(t[0]), glm::dvec3(t[2]) - glm::dvec3(t[0]));
        EXPECT_GT(glm::dot(n, c), 0.999 * glm::length(c)) << "not the counter-clockwise normal";
        const double mag = glm::length(glm::dvec3(t[0])) + 1.0;
        for (const glm::vec3& v : t) EXPECT_NEAR(glm::dot(n, glm::dvec3(v)), p.w, 4e-7 * mag);
    }
    const glm::vec3 a(1.0f, 2.0f, 3.0f);
    EXPECT_EQ(triangle_plane(Triangle{a, a, a + glm::vec3(1.0f)}), glm::vec4(0.0f));
}

}  // namespace
}  // namespace gridshadow
