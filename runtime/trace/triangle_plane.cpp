#include "triangle_plane.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace gridshadow {
namespace {

// The exact unit normal to double precision: within a few 2^-53 of it.
glm::dvec3 unit_normal(const Triangle& t) {
    const glm::dvec3 v0(t[0]);
    const glm::dvec3 c = glm::cross(glm::dvec3(t[1]) - v0, glm::dvec3(t[2]) - v0);
    const double len = glm::length(c);
    return len > 0.0 ? c / len : glm::dvec3(0.0);
}

}  // namespace

glm::vec4 triangle_plane(const Triangle& t) {
    const glm::vec3 n(unit_normal(t));
    if (n == glm::vec3(0.0f)) return glm::vec4(0.0f);
    // The offset of the rounded normal halfway between its vertices' extremes, so the float plane
    // strays from the triangle as little as it can (its distance peaks at a vertex).
    double lo = INFINITY, hi = -INFINITY;
    for (const glm::vec3& v : t) {
        const double h = glm::dot(glm::dvec3(n), glm::dvec3(v));
        lo = std::min(lo, h);
        hi = std::max(hi, h);
    }
    return glm::vec4(n, static_cast<float>(0.5 * (lo + hi)));
}

float plane_stray(const Triangle& t, glm::vec4 plane) {
    double worst = 0.0;
    for (const glm::vec3& v : t)
        worst = std::max(worst, std::abs(glm::dot(glm::dvec3(glm::vec3(plane)), glm::dvec3(v)) - static_cast<double>(plane.w)));
    const auto f = static_cast<float>(worst);
    return static_cast<double>(f) >= worst ? f : std::nextafter(f, INFINITY);
}

glm::vec4 triangle_anchor(const Triangle& t) {
    const glm::dvec3 exact = unit_normal(t);
    const glm::vec3 n(exact);
    int best = 0;
    double best_reach = INFINITY;
    for (int k = 0; k < 3; ++k) {
        double reach = 0.0;
        for (const glm::vec3& v : t) reach = std::max(reach, glm::length(glm::dvec3(v) - glm::dvec3(t[k])));
        if (reach < best_reach) {
            best_reach = reach;
            best = k;
        }
    }
    // |n - exact| plus the double normal's own error (a few 2^-53, bounded by 2^-48), rounded up.
    const double nu = glm::length(glm::dvec3(n) - exact) + std::ldexp(1.0, -48);
    const auto f = static_cast<float>(nu);
    return glm::vec4(t[best], static_cast<double>(f) >= nu ? f : std::nextafter(f, INFINITY));
}

}  // namespace gridshadow
