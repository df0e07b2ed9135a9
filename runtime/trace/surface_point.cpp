#include "surface_point.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace gridshadow {
namespace {

// Knuth's TwoSum: s + e = a + b exactly.
void two_sum(float a, float b, float& s, float& e) {
    s = a + b;
    const float bb = s - a;
    e = (a - (s - bb)) + (b - bb);
}

// Dekker's product with Veltkamp's split (4097 = 2^12 + 1): p + e = a b exactly.
void two_product(float a, float b, float& p, float& e) {
    const float ca = 4097.0f * a, ah = ca - (ca - a), al = a - ah;
    const float cb = 4097.0f * b, bh = cb - (cb - b), bl = b - bh;
    p = a * b;
    e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

}  // namespace

std::string glsl_offset_defines() { return "#define GS_OFFSET_ULPS " + std::to_string(kOffsetUlps) + ".0\n"; }

float exponent_ulp(float m) {
    return std::bit_cast<float>(std::bit_cast<uint32_t>(m) & 0x7f800000u) * (1.0f / 8388608.0f);
}

float plane_residual(glm::vec3 p, glm::vec3 n, glm::vec3 a) {
    float d[3], dl[3], ph[3], pl[3];
    for (int i = 0; i < 3; ++i) {
        two_sum(p[i], -a[i], d[i], dl[i]);
        two_product(n[i], d[i], ph[i], pl[i]);
    }
    float s1, e1, s2, e2;
    two_sum(ph[0], ph[1], s1, e1);
    two_sum(s1, ph[2], s2, e2);
    const float err = (e1 + e2) + ((pl[0] + pl[1] + pl[2]) + ((n[0] * dl[0] + n[1] * dl[1]) + n[2] * dl[2]));
    return s2 + err;
}

glm::vec3 project_to_plane(glm::vec3 p, glm::vec4 plane, glm::vec4 anchor) {
    const glm::vec3 n(plane);
    const float r = plane_residual(p, n, glm::vec3(anchor));
    return {p.x - r * n.x, p.y - r * n.y, p.z - r * n.z};
}

float plane_tilt(glm::vec3 q, glm::vec4 anchor) {
    const float dx = q.x - anchor.x, dy = q.y - anchor.y, dz = q.z - anchor.z;
    const float len = std::sqrt((dx * dx + dy * dy) + dz * dz);
    return anchor.w * len * (1.0f + 1.0f / 262144.0f);
}

glm::vec3 offset_ray_origin(glm::vec3 q, glm::vec3 n, float tilt) {
    const float m = (std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z)}) + tilt) * (1.0f + 1.0f / 1048576.0f);
    const float s = static_cast<float>(kOffsetUlps) * exponent_ulp(m) + tilt;
    return {q.x + s * n.x, q.y + s * n.y, q.z + s * n.z};
}

}  // namespace gridshadow
