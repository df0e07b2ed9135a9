#include "segment_box.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>

namespace gridshadow {
namespace {

float inverse(float d) { return 1.0f / (std::abs(d) > 1e-30f ? d : (d < 0.0f ? -1e-30f : 1e-30f)); }

// The reciprocal of a clamped component, 1 / 1e-30 in float.
const float kFlatInverse = 1.0f / 1e-30f;

// Denormal coordinates of the origin and the box as 0 (box.glsl does the same): drivers differ in
// whether they flush denormal operands (llvmpipe does in some expressions and not in others,
// docs/design.md §8), and the test must decide alike everywhere. Flushing both keeps every order
// between the origin and a plane but makes two denormals equal: the box is then met, never
// missed.
float flush(float x) { return std::abs(x) < 0x1p-126f ? 0.0f : x; }

}  // namespace

glm::vec3 box_inverse(glm::vec3 d) { return {inverse(d.x), inverse(d.y), inverse(d.z)}; }

bool segment_meets_box(glm::vec3 lo, glm::vec3 hi, glm::vec3 o, glm::vec3 inv, float t_max, float* t_in) {
    float t_near[3], t_far[3];
    for (int a = 0; a < 3; ++a) {
        const bool neg = inv[a] < 0.0f;
        const float near_plane = flush(neg ? hi[a] : lo[a]), far_plane = flush(neg ? lo[a] : hi[a]), origin = flush(o[a]);
        t_near[a] = (near_plane - origin) * inv[a];
        t_far[a] = (far_plane - origin) * inv[a];
        // An axis the ray does not move along (its reciprocal clamped): inside the slab for every
        // t, however close to a face o lies (1e30 times 0 would end the slab at t = 0).
        if (std::abs(inv[a]) >= kFlatInverse && t_far[a] >= 0.0f) t_far[a] = INFINITY;
    }
    const float enter = std::max(std::max(t_near[0], t_near[1]), std::max(t_near[2], 0.0f));
    const float leave = std::min(std::min(t_far[0], t_far[1]), std::min(t_far[2], t_max)) * kBoxFarScale;
    if (t_in) *t_in = enter;
    return enter <= leave;
}

std::string glsl_box_defines() {
    return fmt::format("#define GS_BOX_FAR_SCALE uintBitsToFloat({}u)\n#define GS_BOX_FLAT_INVERSE uintBitsToFloat({}u)\n",
                       std::bit_cast<uint32_t>(kBoxFarScale), std::bit_cast<uint32_t>(kFlatInverse));
}

}  // namespace gridshadow
