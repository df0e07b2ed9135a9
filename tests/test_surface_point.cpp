// The surface point and the ray origin (runtime/trace/surface_point.hpp, offset.glsl): the
// residual is exact to its final rounding, and every origin lies strictly on the visible side of
// its triangle's exact plane and within the stated bound of it, judged in double against the
// exact plane through the float vertices (docs/design.md §2 C4). Each check bites on a variant
// that does less.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "surface_point.hpp"
#include "triangle_plane.hpp"

namespace gridshadow {
namespace {

double ulp_of(double m) { return static_cast<double>(exponent_ulp(static_cast<float>(m))); }

// The offset is kOffsetUlps ulps of the point's magnitude (plus the tilt), along the normal: it
// scales with the coordinates, never with the scene's extent.
TEST(SurfacePoint, OffsetIsUlpsOfTheMagnitudePlusTheTilt) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (float mag : {1e-3f, 1.0f, 3.0f, 1e3f, 1e6f}) {
        const glm::vec3 q(mag, -mag, 0.5f * mag);
        const glm::vec3 o = offset_ray_origin(q, n, 0.0f);
        const float pow2 = std::exp2(std::floor(std::log2(mag)));
        EXPECT_EQ(o.x, q.x);
        EXPECT_EQ(o.y, q.y);
        EXPECT_EQ(o.z - q.z, kOffsetUlps * (std::nextafter(pow2, INFINITY) - pow2)) << mag;
    }
    // Just below a power of two the origin's coordinates round at the next one's spacing: M is
    // widened so that spacing is the unit (the offset is 2 of its ulps, then rounded).
    const float below = std::nextafter(1024.0f, 0.0f), above = std::nextafter(1024.0f, INFINITY) - 1024.0f;
    const glm::vec3 o = offset_ray_origin(glm::vec3(0.0f, 0.0f, below), n, 0.0f);
    EXPECT_GE(o.z - below, kOffsetUlps * above - 0.5f * above);
    EXPECT_GT(o.z - below, kOffsetUlps * (below - std::nextafter(below, 0.0f)) + 0.5f * above);
    // The tilt adds; a tilted normal splits the offset between the axes.
    const glm::vec3 f = offset_ray_origin(glm::vec3(1.0f, 1.0f, 1.0f), n, 1e-3f);
    EXPECT_NEAR(f.z - 1.0f, 1e-3f + kOffsetUlps * std::ldexp(1.0f, -23), std::ldexp(1.0f, -23));
    const glm::vec3 d = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
    const glm::vec3 g = offset_ray_origin(glm::vec3(2.0f), d, 0.0f);
    EXPECT_GT(g.x, 2.0f);
    EXPECT_GT(g.z, 2.0f);
    EXPECT_EQ(g.y, 2.0f);
}

// A triangle's anchor is one of its vertices, and nu bounds the stored normal's error: 0 but for
// the double normal's rounding on an axis-aligned triangle, at most about 2^-24 on any.
TEST(SurfacePoint, AnchorIsAVertexAndBoundsTheNormalsError) {
    const Triangle flat{glm::vec3(0, 0, 3), glm::vec3(5, 0, 3), glm::vec3(0, 5, 3)};
    const glm::vec4 a = triangle_anchor(flat);
    EXPECT_EQ(glm::vec3(a), flat[0]) << "the right angle's vertex reaches least far";
    EXPECT_LE(a.w, std::ldexp(1.0f, -47));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int k = 0; k < 2000; ++k) {
        const Triangle t{glm::vec3(u(rng), u(rng), u(rng)), glm::vec3(u(rng), u(rng), u(rng)),
                         glm::vec3(u(rng), u(rng), u(rng))};
        const glm::vec4 plane = triangle_plane(t), anchor = triangle_anchor(t);
        if (plane == glm::vec4(0.0f)) continue;
        const glm::dvec3 v0(t[0]);
        const glm::dvec3 exact = glm::normalize(glm::cross(glm::dvec3(t[1]) - v0, glm::dvec3(t[2]) - v0));
        EXPECT_TRUE(glm::vec3(anchor) == t[0] || glm::vec3(anchor) == t[1] || glm::vec3(anchor) == t[2]);
        EXPECT_GE(static_cast<double>(anchor.w), glm::length(glm::dvec3(glm::vec3(plane)) - exact));
        EXPECT_LE(anchor.w, std::ldexp(1.0f, -23));
    }
}

// The residual is the exact n . (p - a) but for its final rounding; the float dot product of
// p - a misses it by ulps of |p - a| (a large triangle's ulps of S).
TEST(SurfacePoint, ResidualIsExactToItsRounding) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    double worst = 0.0, worst_naive = 0.0;
    for (int k = 0; k < 20000; ++k) {
        const float mag = std::exp2(static_cast<float>(rng() % 40) - 10.0f);
        const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        const glm::vec3 a(mag * u(rng), mag * u(rng), mag * u(rng));
        // A point of the plane (rounded) within the triangle's reach, a few of its ulps off.
        glm::vec3 t = glm::cross(n, glm::vec3(u(rng), u(rng), u(rng)));
        const glm::vec3 p = a + mag * t;
        long double exact = 0.0L;
        for (int i = 0; i < 3; ++i) exact += static_cast<long double>(n[i]) * (static_cast<long double>(p[i]) - a[i]);
        const double scale = static_cast<double>(mag);
        const float r = plane_residual(p, n, a);
        const glm::vec3 d = p - a;
        const float naive = glm::dot(n, d);
        // Beyond half an ulp of the result: a 2^-40 |p - a| allowance for the u^2 terms.
        const double excess = std::abs(static_cast<double>(r - exact)) - 0.5 * ulp_of(std::abs(static_cast<double>(exact)));
        worst = std::max(worst, excess / scale);
        worst_naive = std::max(worst_naive, std::abs(static_cast<double>(naive - exact)) / scale);
    }
    EXPECT_LE(worst, std::ldexp(1.0, -40));
    std::cout << "[ broken   ] the float dot product of p - a: off by " << worst_naive << " |p - a|\n";
    EXPECT_GT(worst_naive, std::ldexp(1.0, -26)) << "the test cannot tell an inexact residual";
}

// How points reach the plane before their origin is made.
enum class Variant {
    product,       // the product: the exact residual from the anchor, kOffsetUlps + the tilt
    one_ulp,       // an offset of one ulp of M, below the point's error
    no_tilt,       // the tilt left out (a large rotated triangle's normal error)
    naive_residual,  // the residual as the float dot product of p - a
};

struct OriginStats {
    int below = 0;            // origins not strictly on the visible side of the exact plane
    int beyond_bound = 0;     // above 3.74 ulp(M) + 2 tilt (the bound surface_point.hpp states)
    double max_height_ulps = 0.0;  // h - 2 tilt, in ulps of M
};

// Random triangles at magnitudes 1e-3..1e6, sizes 2^-12 of that up to twice it (a ground under
// the scene), both sides; the surface point is a float point of the triangle (barycentric, as an
// interpolated position) moved off the plane by up to 64 of its ulps (a view ray's point), then
// projected, then offset. Judged in double against the exact plane through the float vertices:
// o - v0 is exact in double, the double normal within 2^-50, far below any ulp involved.
OriginStats origins(Variant variant) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), b(0.0f, 1.0f);
    OriginStats st;
    for (float mag : {1e-3f, 1.0f, 1e3f, 1e5f, 1e6f}) {
        for (int k = 0; k < 16000; ++k) {
            const glm::vec3 c(mag * u(rng), mag * u(rng), mag * u(rng));
            const float size = mag * std::exp2(1.0f - 13.0f * b(rng));
            const Triangle t{c + size * glm::vec3(u(rng), u(rng), u(rng)), c + size * glm::vec3(u(rng), u(rng), u(rng)),
                             c + size * glm::vec3(u(rng), u(rng), u(rng))};
            const glm::vec4 plane = triangle_plane(t), anchor = triangle_anchor(t);
            if (plane == glm::vec4(0.0f)) continue;
            const float b1 = b(rng), b2 = b(rng) * (1.0f - b1);
            const glm::vec3 n(plane);
            const glm::vec3 p_in = t[0] + b1 * (t[1] - t[0]) + b2 * (t[2] - t[0]);
            const float m_in = std::max({std::abs(p_in.x), std::abs(p_in.y), std::abs(p_in.z)});
            const glm::vec3 p = p_in + (64.0f * u(rng) * exponent_ulp(m_in)) * n;
            glm::vec3 q = project_to_plane(p, plane, anchor);
            if (variant == Variant::naive_residual) q = p - glm::dot(n, p - glm::vec3(anchor)) * n;
            const float tilt = variant == Variant::no_tilt ? 0.0f : plane_tilt(q, anchor);
            const glm::vec3 side = k % 2 ? n : -n;
            glm::vec3 o = offset_ray_origin(q, side, tilt);
            const float m = (std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z)}) + tilt) * (1.0f + 1.0f / 1048576.0f);
            if (variant == Variant::one_ulp) o = q + exponent_ulp(m) * side;
            const glm::dvec3 v0(t[0]);
            const glm::dvec3 exact_n = glm::normalize(glm::cross(glm::dvec3(t[1]) - v0, glm::dvec3(t[2]) - v0));
            const double towards = glm::dot(exact_n, glm::dvec3(side)) > 0.0 ? 1.0 : -1.0;
            const double h = towards * glm::dot(exact_n, glm::dvec3(o) - v0);
            const double unit = ulp_of(m);
            st.below += !(h > 0.0);
            st.beyond_bound += h > 3.74 * unit + 2.0 * static_cast<double>(tilt);
            st.max_height_ulps = std::max(st.max_height_ulps, (h - 2.0 * static_cast<double>(tilt)) / unit);
        }
    }
    return st;
}

TEST(SurfacePoint, OriginIsAboveTheExactPlaneAndWithinItsBound) {
    const OriginStats product = origins(Variant::product);
    EXPECT_EQ(product.below, 0);
    EXPECT_EQ(product.beyond_bound, 0);
    std::cout << "[          ] highest origin: 2 tilt + " << product.max_height_ulps << " ulp(M)\n";
    for (const auto& [variant, name] : {std::pair{Variant::one_ulp, "one ulp of M"}, std::pair{Variant::no_tilt, "no tilt"},
                                        std::pair{Variant::naive_residual, "the float residual"}}) {
        const OriginStats broken = origins(variant);
        std::cout << "[ broken   ] " << name << ": " << broken.below << " origins below the plane, " << broken.beyond_bound
                  << " beyond the bound\n";
        EXPECT_GT(broken.below + broken.beyond_bound, 0) << name << ": the test cannot tell it";
    }
}

}  // namespace
}  // namespace gridshadow
