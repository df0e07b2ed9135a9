#pragma once
// The CPU mirror of shaders/light_samples.glsl: where sample k of pixel (x, y) aims on an area
// light, the same floats the shader computes (the same integer sequence, the same float
// expressions in the same order, no contraction: -ffp-contract=off). The checker regenerates every
// sample from it (docs/accuracy.md, "Soft shadows").

#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <gridshadow/view.hpp>

namespace gridshadow {

/// The most samples a frame may take per pixel.
inline constexpr int kMaxLightSamples = 1024;

/// A light as the shaders sample it, derived once per frame from a Light: the values of
/// light_samples.glsl's uniforms. Light::center() is where shading aims (u_light).
struct AreaLightParams {
    int shape = 0;  ///< light_samples.glsl's kLight* (0 point or directional, 1 sphere, 2 rect, 3 sun)
    glm::vec3 center{0.0f};
    float radius2 = 0.0f;  ///< sphere: radius squared
    glm::vec3 corner{0.0f}, edge_u{0.0f}, edge_v{0.0f};
    glm::vec3 sun_axis{0.0f};      ///< sun: the unit direction (normalized in double)
    float sun_one_minus_cos = 0.0f;  ///< sun: 1 - cos(angular radius), as 2 sin^2(radius / 2) in double
    float sun_sin = 0.0f;            ///< sun: sin(angular radius), for the beam test
};

[[nodiscard]] AreaLightParams area_light_params(const Light& light);

/// Why `light` cannot be sampled (a zero or non-finite size, a degenerate rectangle, a sun wider
/// than 45 degrees); empty when it can.
[[nodiscard]] const char* area_light_problem(const Light& light);

[[nodiscard]] uint32_t hash32(uint32_t x);
[[nodiscard]] uint32_t pixel_seed(int x, int y);  ///< x, y: gl_FragCoord's integer part (row 0 = bottom)
[[nodiscard]] uint32_t owen_scramble(uint32_t x, uint32_t seed);
[[nodiscard]] uint32_t sobol_1(uint32_t index);
/// Sample `index` of the pixel whose seed is `seed`, in [0, 1)^2 (multiples of 2^-24).
[[nodiscard]] glm::vec2 sample_uv(uint32_t seed, uint32_t index);
/// (cos, sin) of 2 pi v as gs_cos_sin_turn computes them.
[[nodiscard]] glm::vec2 cos_sin_turn(float v);
[[nodiscard]] glm::vec3 cone_direction(glm::vec3 axis, float one_minus_cos, glm::vec2 uv);

/// One sample's shadow segment: origin + t dir, t in [0, t_max].
struct LightSampleRay {
    glm::vec3 dir{0.0f};
    float t_max = 1.0f;
};

/// gs_light_sample: the segment of sample `uv` from ray origin `origin`.
[[nodiscard]] LightSampleRay light_sample(const AreaLightParams& light, glm::vec3 origin, glm::vec2 uv);

}  // namespace gridshadow
