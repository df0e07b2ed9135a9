#include "smooth_normals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace gridshadow {
namespace {

struct PositionKey {
    std::uint32_t x, y, z;
    bool operator==(const PositionKey&) const = default;
};

struct PositionHash {
    std::size_t operator()(const PositionKey& k) const {
        std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (k.y + 0x7F4A7C15ull) * 0xBF58476D1CE4E5B9ull;
        h ^= (k.z + 0x94D049BBull) * 0x94D049BB133111EBull;
        return static_cast<std::size_t>(h ^ (h >> 31));
    }
};

PositionKey key_of(const glm::vec3& v) {
    // +0 and -0 are one position.
    const glm::vec3 w = v + glm::vec3(0.0f);
    PositionKey k;
    std::memcpy(&k.x, &w.x, 4);
    std::memcpy(&k.y, &w.y, 4);
    std::memcpy(&k.z, &w.z, 4);
    return k;
}

}  // namespace

std::vector<glm::vec3> smooth_corner_normals(const SceneGeometry& scene, float crease_degrees) {
    const std::size_t n = scene.triangles.size();
    std::vector<glm::dvec3> face(n);
    std::vector<glm::dvec3> angle(n);  // the triangle's angle at each corner
    std::unordered_map<PositionKey, std::vector<std::uint32_t>, PositionHash> around;  // corner = 3t + c
    around.reserve(n * 2);
    for (std::size_t t = 0; t < n; ++t) {
        const Triangle& tri = scene.triangles[t];
        const glm::dvec3 a(tri[0]), b(tri[1]), c(tri[2]);
        const glm::dvec3 cr = glm::cross(b - a, c - a);
        const double len = glm::length(cr);
        face[t] = len > 0.0 ? cr / len : glm::dvec3(0.0);
        const glm::dvec3 p[3] = {a, b, c};
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
            const double l1 = glm::length(e1), l2 = glm::length(e2);
            angle[t][k] = l1 > 0.0 && l2 > 0.0 ? std::acos(std::clamp(glm::dot(e1, e2) / (l1 * l2), -1.0, 1.0)) : 0.0;
            around[key_of(tri[k])].push_back(static_cast<std::uint32_t>(3 * t + static_cast<std::size_t>(k)));
        }
    }
    const double cos_crease = std::cos(static_cast<double>(crease_degrees) * 3.14159265358979323846 / 180.0);
    std::vector<glm::vec3> out(3 * n, glm::vec3(0.0f));
    for (std::size_t t = 0; t < n; ++t) {
        if (face[t] == glm::dvec3(0.0)) continue;
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 sum(0.0);
            for (const std::uint32_t corner : around[key_of(scene.triangles[t][k])]) {
                const std::size_t u = corner / 3;
                const double d = glm::dot(face[t], face[u]);
                if (std::abs(d) < cos_crease) continue;
                sum += (d < 0.0 ? -1.0 : 1.0) * angle[u][static_cast<int>(corner % 3)] * face[u];
            }
            const double len = glm::length(sum);
            out[3 * t + static_cast<std::size_t>(k)] = glm::vec3(len > 0.0 ? sum / len : face[t]);
        }
    }
    return out;
}

}  // namespace gridshadow
