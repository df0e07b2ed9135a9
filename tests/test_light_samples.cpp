// The light-sample sequence on the CPU (runtime/trace/light_samples.hpp, the mirror of
// shaders/light_samples.glsl; docs/design.md §9): the properties it is documented with. The GPU's
// samples are this sequence bit for bit (SoftShadows.* in test_soft_shadows.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include <glm/geometric.hpp>

#include "light_samples.hpp"

namespace gridshadow {
namespace {

// An Owen-scrambled Sobol sequence is a (0, m, 2)-net in base 2 for every prefix of 2^m points:
// each elementary interval of area 2^-m (2^a by 2^(m-a) cells) holds exactly one point. The
// index shuffle keeps that (it permutes within each prefix of 2^m). Any other sequence, an
// unscrambled one with a shared seed aside, fails it for some m.
TEST(LightSamples, EveryPowerOfTwoPrefixIsA02Net) {
    for (uint32_t seed : {pixel_seed(0, 0), pixel_seed(17, 3), pixel_seed(1023, 1023)}) {
        for (int m : {2, 4, 6, 8}) {
            const uint32_t n = 1u << m;
            for (int a = 0; a <= m; ++a) {
                std::set<std::pair<uint32_t, uint32_t>> cells;
                for (uint32_t k = 0; k < n; ++k) {
                    const glm::vec2 uv = sample_uv(seed, k);
                    ASSERT_GE(uv.x, 0.0f);
                    ASSERT_LT(uv.x, 1.0f);
                    cells.insert({static_cast<uint32_t>(uv.x * float(1u << a)), static_cast<uint32_t>(uv.y * float(1u << (m - a)))});
                }
                EXPECT_EQ(cells.size(), n) << "seed " << seed << " m " << m << " a " << a;
            }
        }
    }
}

// Neighbouring pixels take different points (decorrelated), and one pixel's samples differ.
TEST(LightSamples, PixelsAreDecorrelated) {
    std::set<std::pair<float, float>> first;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) first.insert({sample_uv(pixel_seed(x, y), 0).x, sample_uv(pixel_seed(x, y), 0).y});
    EXPECT_EQ(first.size(), 256u);
}

// The shader's trigonometry-free cos and sin: within 2 ulps of the true values (in magnitude
// 1), the quadrant's signs right.
TEST(LightSamples, CosSinTurnIsAccurate) {
    double worst = 0.0;
    for (int i = 0; i < (1 << 16); ++i) {
        const float v = static_cast<float>(i) / 65536.0f;
        const glm::vec2 cs = cos_sin_turn(v);
        const double a = 2.0 * std::numbers::pi * v;
        worst = std::max({worst, std::abs(cs.x - std::cos(a)), std::abs(cs.y - std::sin(a))});
    }
    EXPECT_LT(worst, 2.0 * 0x1p-23) << worst;
}

// A sphere's samples lie on the sphere, inside the cone it subtends, and fill it: their
// directions' mean is the axis and their spread the cone's (uniform in solid angle: the mean of
// 1 - cos theta is half its largest).
TEST(LightSamples, SphereSamplesAreUniformInTheConeAndOnTheSphere) {
    Light l{false, glm::vec3(1.0f, -2.0f, 9.0f), LightShape::sphere, 0.7f};
    const AreaLightParams p = area_light_params(l);
    const glm::vec3 o(0.25f, 0.5f, 0.0f);
    const glm::dvec3 d = glm::dvec3(l.value) - glm::dvec3(o);
    const double dist = glm::length(d), sin_max = 0.7 / dist, omc_max = 1.0 - std::sqrt(1.0 - sin_max * sin_max);
    double omc_sum = 0.0;
    const int n = 4096;
    for (int k = 0; k < n; ++k) {
        const LightSampleRay s = light_sample(p, o, sample_uv(pixel_seed(5, 7), static_cast<uint32_t>(k)));
        const glm::dvec3 end = glm::dvec3(o) + glm::dvec3(s.dir);
        EXPECT_NEAR(glm::length(end - glm::dvec3(l.value)), 0.7, 4e-6);
        const double omc = 1.0 - glm::dot(glm::normalize(glm::dvec3(s.dir)), d / dist);
        EXPECT_LE(omc, omc_max * (1.0 + 1e-4));
        omc_sum += omc;
    }
    EXPECT_NEAR(omc_sum / n / omc_max, 0.5, 0.01);
}

// A rectangle's samples lie in it, uniform in area (their coordinates' means are the middle); the
// sun's directions lie in its disc, uniform in solid angle.
TEST(LightSamples, RectAndSunSamplesLieOnTheLight) {
    const Light rect{false, glm::vec3(-1.0f, 2.0f, 8.0f), LightShape::rect, 0.0f, glm::vec3(2.0f, 0.0f, 0.5f),
                     glm::vec3(0.0f, 1.5f, 0.0f)};
    const Light sun{true, glm::vec3(0.3f, -0.2f, 1.0f), LightShape::sun, 0.05f};
    const glm::vec3 o(0.1f, 0.2f, 0.0f);
    const int n = 4096;
    double a_sum = 0.0, b_sum = 0.0, omc_sum = 0.0;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(sun.value));
    const double omc_max = 1.0 - std::cos(0.05);
    for (int k = 0; k < n; ++k) {
        const glm::vec2 uv = sample_uv(pixel_seed(3, 4), static_cast<uint32_t>(k));
        // The rectangle's point: o + dir = corner + a u + b v, a and b by least squares.
        const glm::dvec3 q = glm::dvec3(o) + glm::dvec3(light_sample(area_light_params(rect), o, uv).dir) - glm::dvec3(rect.value);
        const glm::dvec3 u(rect.edge_u), v(rect.edge_v);
        const double uu = glm::dot(u, u), vv = glm::dot(v, v), uv_ = glm::dot(u, v), det = uu * vv - uv_ * uv_;
        const double a = (glm::dot(q, u) * vv - glm::dot(q, v) * uv_) / det, b = (glm::dot(q, v) * uu - glm::dot(q, u) * uv_) / det;
        EXPECT_GE(a, -1e-6);
        EXPECT_LE(a, 1.0 + 1e-6);
        EXPECT_GE(b, -1e-6);
        EXPECT_LE(b, 1.0 + 1e-6);
        EXPECT_LT(glm::length(q - (a * u + b * v)), 1e-5);  // in its plane
        a_sum += a;
        b_sum += b;
        const LightSampleRay s = light_sample(area_light_params(sun), o, uv);
        EXPECT_EQ(s.t_max, 3.0e38f);
        const double omc = 1.0 - glm::dot(glm::normalize(glm::dvec3(s.dir)), axis);
        EXPECT_LE(omc, omc_max * (1.0 + 1e-3));
        omc_sum += omc;
    }
    EXPECT_NEAR(a_sum / n, 0.5, 0.005);
    EXPECT_NEAR(b_sum / n, 0.5, 0.005);
    EXPECT_NEAR(omc_sum / n / omc_max, 0.5, 0.01);
}

}  // namespace
}  // namespace gridshadow
