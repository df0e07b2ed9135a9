#include "light_samples.hpp"

#include <algorithm>
#include <cmath>

namespace gridshadow {
namespace {

uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

AreaLightParams area_light_params(const Light& light) {
    AreaLightParams p;
    p.center = light.center();
    switch (light.shape) {
        case LightShape::point: p.shape = 0; break;
        case LightShape::sphere:
            p.shape = 1;
            p.radius2 = light.radius * light.radius;
            break;
        case LightShape::rect:
            p.shape = 2;
            p.corner = light.value;
            p.edge_u = light.edge_u;
            p.edge_v = light.edge_v;
            break;
        case LightShape::sun: {
            p.shape = 3;
            const glm::dvec3 d(light.value);
            p.sun_axis = glm::vec3(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
            const double h = std::sin(0.5 * static_cast<double>(light.radius));
            p.sun_one_minus_cos = static_cast<float>(2.0 * h * h);
            p.sun_sin = static_cast<float>(std::sin(static_cast<double>(light.radius)));
            break;
        }
    }
    return p;
}

const char* area_light_problem(const Light& light) {
    if (!finite(light.value)) return "its position or direction is not finite";
    switch (light.shape) {
        case LightShape::point: return "";
        case LightShape::sphere:
            return light.radius > 0.0f && std::isfinite(light.radius) ? "" : "its radius is not a positive number";
        case LightShape::sun:
            if (!(light.radius > 0.0f) || !(light.radius <= 0.7854f)) return "its angular radius is not in (0, 45] degrees";
            return light.value == glm::vec3(0.0f) ? "its direction is zero" : "";
        case LightShape::rect: {
            if (!finite(light.edge_u) || !finite(light.edge_v)) return "an edge is not finite";
            const glm::dvec3 u(light.edge_u), v(light.edge_v);
            const glm::dvec3 c(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
            return c != glm::dvec3(0.0) ? "" : "its edges are parallel or zero (no area)";
        }
    }
    return "";
}

uint32_t hash32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

uint32_t pixel_seed(int x, int y) {
    return hash32(static_cast<uint32_t>(x) ^ hash32(static_cast<uint32_t>(y) + 0x9e3779b9u));
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    x = reverse_bits(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverse_bits(x);
}

uint32_t sobol_1(uint32_t index) {
    uint32_t y = 0, v = 0x80000000u;
    for (int k = 0; k < 32; ++k, v ^= v >> 1)
        if ((index >> k) & 1u) y ^= v;
    return y;
}

glm::vec2 sample_uv(uint32_t seed, uint32_t index) {
    const uint32_t s = owen_scramble(index, seed);
    const uint32_t x = owen_scramble(reverse_bits(s), hash32(seed ^ 0xa511e9b3u));
    const uint32_t y = owen_scramble(sobol_1(s), hash32(seed ^ 0x63d83595u));
    constexpr float kInv24 = 1.0f / 16777216.0f;
    return {static_cast<float>(x >> 8) * kInv24, static_cast<float>(y >> 8) * kInv24};
}

glm::vec2 cos_sin_turn(float v) {
    const float e = v * 4.0f;
    const float q = std::floor(e);
    const float x = (e - q) * 1.57079637f;
    const float x2 = x * x;
    const float s = x * (1.0f + x2 * (-0.166666672f + x2 * (0.00833333377f + x2 * (-0.000198412701f +
                    x2 * (2.75573188e-06f + x2 * -2.50521079e-08f)))));
    const float c = 1.0f + x2 * (-0.5f + x2 * (0.0416666679f + x2 * (-0.00138888892f + x2 * (2.48015876e-05f +
                    x2 * (-2.755732e-07f + x2 * 2.08767559e-09f)))));
    return q < 0.5f ? glm::vec2(c, s) : (q < 1.5f ? glm::vec2(-s, c) : (q < 2.5f ? glm::vec2(-c, -s) : glm::vec2(s, -c)));
}

glm::vec3 cone_direction(glm::vec3 a, float m, glm::vec2 uv) {
    const float omc = uv.x * m;
    const float sin2 = omc * (2.0f - omc);
    const float cos_t = 1.0f - omc;
    const float sin_t = std::sqrt(std::max(sin2, 0.0f));
    const glm::vec2 cs = cos_sin_turn(uv.y);
    const float sgn = a.z >= 0.0f ? 1.0f : -1.0f;
    const float k = -1.0f / (sgn + a.z);
    const float b = a.x * a.y * k;
    const glm::vec3 b1(1.0f + sgn * a.x * a.x * k, sgn * b, -sgn * a.x);
    const glm::vec3 b2(b, sgn + a.y * a.y * k, -a.y);
    glm::vec3 w;
    for (int i = 0; i < 3; ++i) w[i] = cos_t * a[i] + sin_t * (cs.x * b1[i] + cs.y * b2[i]);
    return w;
}

LightSampleRay light_sample(const AreaLightParams& l, glm::vec3 o, glm::vec2 uv) {
    LightSampleRay r;
    if (l.shape == 2) {
        for (int i = 0; i < 3; ++i) {
            const float p = l.corner[i] + uv.x * l.edge_u[i] + uv.y * l.edge_v[i];
            r.dir[i] = p - o[i];
        }
    } else if (l.shape == 3) {
        r.dir = cone_direction(l.sun_axis, l.sun_one_minus_cos, uv);
        r.t_max = 3.0e38f;
    } else {
        const glm::vec3 d(l.center.x - o.x, l.center.y - o.y, l.center.z - o.z);
        const float dist2 = d.x * d.x + d.y * d.y + d.z * d.z;
        const float sin2_max = l.radius2 / dist2;
        if (sin2_max >= 1.0f) {
            r.dir = d;
        } else {
            const float m = sin2_max / (1.0f + std::sqrt(1.0f - sin2_max));
            const float dist = std::sqrt(dist2);
            const glm::vec3 a(d.x / dist, d.y / dist, d.z / dist);
            const glm::vec3 w = cone_direction(a, m, uv);
            const float wd = w.x * d.x + w.y * d.y + w.z * d.z;
            const glm::vec3 q(d.x - wd * w.x, d.y - wd * w.y, d.z - wd * w.z);
            const float h = l.radius2 - (q.x * q.x + q.y * q.y + q.z * q.z);
            const float t_hit = wd - std::sqrt(std::max(h, 0.0f));
            r.dir = glm::vec3(t_hit * w.x, t_hit * w.y, t_hit * w.z);
        }
    }
    return r;
}

}  // namespace gridshadow
