#include "triangle_plane.hpp"

#include <glm/geometric.hpp>

namespace gridshadow {

glm::vec4 triangle_plane(const Triangle& t) {
    const glm::dvec3 v0(t[0]);
    const glm::dvec3 c = glm::cross(glm::dvec3(t[1]) - v0, glm::dvec3(t[2]) - v0);
    const double len = glm::length(c);
    if (!(len > 0.0)) return glm::vec4(0.0f);
    const glm::vec3 n(c / len);
    // The offset of the rounded normal, so the float plane passes through v0 as closely as it can.
    return glm::vec4(n, static_cast<float>(glm::dot(glm::dvec3(n), v0)));
}

}  // namespace gridshadow
