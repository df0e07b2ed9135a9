// Shading normals: sharp where faces meet at more than the crease angle, smooth on curved
// surfaces (against the analytic normal of a sphere), indifferent to winding, zero for
// degenerate triangles.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "smooth_normals.hpp"

namespace gridshadow {
namespace {

SceneGeometry sphere(int rings, int segments, bool flip_odd) {
    SceneGeometry g;
    const auto at = [&](int r, int s) {
        if (r == 0 || r == rings) return glm::vec3(0.0f, 0.0f, r == 0 ? 1.0f : -1.0f);  // one pole vertex
        const double th = M_PI * r / rings, ph = 2 * M_PI * (s % segments) / segments;
        return glm::vec3(glm::dvec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            Triangle a{at(r, s), at(r + 1, s), at(r + 1, s + 1)}, b{at(r, s), at(r + 1, s + 1), at(r, s + 1)};
            for (Triangle t : {a, b}) {
                if (flip_odd && g.triangles.size() % 2 == 1) std::swap(t[1], t[2]);
                g.triangles.push_back(t);
                g.caster.push_back(1);
            }
        }
    return g;
}

TEST(SmoothNormals, SphereCornersFollowTheSurfaceWhateverTheWinding) {
    for (const bool flip : {false, true}) {
        const SceneGeometry g = sphere(24, 48, flip);
        const std::vector<glm::vec3> n = smooth_corner_normals(g, 60.0f);
        ASSERT_EQ(n.size(), 3 * g.triangles.size());
        double worst = 0.0, worst_face = 0.0;
        for (std::size_t t = 0; t < g.triangles.size(); ++t) {
            const glm::vec3 face = glm::normalize(glm::cross(g.triangles[t][1] - g.triangles[t][0], g.triangles[t][2] - g.triangles[t][0]));
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 radial = glm::normalize(g.triangles[t][k]);
                if (glm::length(face) == 0.0f || std::isnan(face.x)) continue;  // the poles' degenerate ones
                const glm::vec3 c = n[3 * t + static_cast<std::size_t>(k)];
                EXPECT_GT(glm::dot(c, face), 0.0f) << "oriented like its own face";
                worst = std::max(worst, std::acos(std::min(1.0, static_cast<double>(std::abs(glm::dot(c, radial))))));
                worst_face = std::max(worst_face, std::acos(std::min(1.0, static_cast<double>(std::abs(glm::dot(face, radial))))));
            }
        }
        // Within 1.5 degrees of the true normal, where the facets are off by several.
        EXPECT_LT(worst * 180.0 / M_PI, 1.5) << (flip ? "alternate windings" : "one winding");
        EXPECT_GT(worst_face * 180.0 / M_PI, 3.0);
    }
}

TEST(SmoothNormals, EdgesSharperThanTheCreaseStaySharp) {
    // Two triangles folded along x = 0 by `fold` degrees, and a degenerate one.
    for (const float fold : {30.0f, 90.0f}) {
        const float r = glm::radians(fold);
        SceneGeometry g;
        g.triangles = {{glm::vec3(0, 0, 0), glm::vec3(0, 1, 0), glm::vec3(-1, 0, 0)},
                       {glm::vec3(0, 0, 0), glm::vec3(std::cos(r), 0, std::sin(r)), glm::vec3(0, 1, 0)},
                       {glm::vec3(5, 5, 5), glm::vec3(6, 6, 6), glm::vec3(7, 7, 7)}};
        g.caster = {1, 1, 1};
        const std::vector<glm::vec3> n = smooth_corner_normals(g, 60.0f);
        const glm::vec3 face0(0, 0, 1);
        const float to_face = glm::degrees(std::acos(std::min(1.0f, glm::dot(n[0], face0))));
        if (fold < 60.0f) EXPECT_NEAR(to_face, fold / 2, 1.0f) << "smoothed across a gentle fold";
        else EXPECT_NEAR(to_face, 0.0f, 1e-3f) << "kept sharp across a 90-degree fold";
        for (int k = 0; k < 3; ++k) EXPECT_EQ(n[6 + static_cast<std::size_t>(k)], glm::vec3(0.0f));
    }
}

}  // namespace
}  // namespace gridshadow
