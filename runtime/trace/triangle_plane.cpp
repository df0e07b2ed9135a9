#include "triangle_plane.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace gridshadow {

glm::vec4 triangle_plane(const Triangle& t) {
    const glm::dvec3 v0(t[0]);
    const glm::dvec3 c = glm::cross(glm::dvec3(t[1]) - v0, glm::dvec3(t[2]) - v0);
    const double len = glm::length(c);
    if (!(len > 0.0)) return glm::vec4(0.0f);
    const glm::vec3 n(c / len);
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

}  // namespace gridshadow
