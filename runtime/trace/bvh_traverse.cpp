#include "bvh_traverse.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace gridshadow {
namespace {

// bvh_traverse.glsl's reciprocal: zero components as +-1e-30 first (never 0 or inf), the sign of a
// zero taken as positive, as GLSL's comparison does.
float bvh_inv(float d) { return 1.0f / (std::abs(d) > 1e-30f ? d : (d < 0.0f ? -1e-30f : 1e-30f)); }

// The reciprocal of the clamped components, 1 / 1e-30 in float.
const float kBvhFlatInverse = 1.0f / 1e-30f;

struct ChildSpan {
    bool hit = false;
    float t_in = 0.0f;
};

// The slab test of child k's box against o + t dir, t in [0, t_max].
ChildSpan child_span(const BvhNode& n, int k, glm::vec3 o, glm::vec3 inv, float t_max) {
    const float* axis[3] = {n.x, n.y, n.z};
    float t_near[3], t_far[3];
    for (int a = 0; a < 3; ++a) {
        const float lo = axis[a][2 * k], hi = axis[a][2 * k + 1];
        const bool neg = inv[a] < 0.0f;
        const float near_plane = neg ? hi : lo, far_plane = neg ? lo : hi;
        t_near[a] = (near_plane - o[a]) * inv[a];
        t_far[a] = (far_plane - o[a]) * inv[a];
        // An axis the ray does not move along (its reciprocal clamped): inside the slab for every
        // t, however close to a face o lies (1e30 times 0 would end the slab at t = 0).
        if (std::abs(inv[a]) >= kBvhFlatInverse && t_far[a] >= 0.0f) t_far[a] = INFINITY;
    }
    const float t_in = std::max(std::max(t_near[0], t_near[1]), std::max(t_near[2], 0.0f));
    const float t_out = std::min(std::min(t_far[0], t_far[1]), std::min(t_far[2], t_max)) * kBvhFarScale;
    return {t_in <= t_out, t_in};
}

}  // namespace

bool trace_shadow_ray_bvh_cpu(const GridScene& gs, const ShadowRay& ray, BvhCounters* counters) {
    const Bvh& bvh = gs.bvh;
    const glm::vec3 inv(bvh_inv(ray.dir.x), bvh_inv(ray.dir.y), bvh_inv(ray.dir.z));
    std::vector<uint32_t> stack;
    stack.reserve(static_cast<std::size_t>(bvh.depth));
    uint32_t node = 0;
    for (;;) {
        const BvhNode& n = bvh.nodes[node];
        if (counters) ++counters->nodes;
        const ChildSpan s0 = child_span(n, 0, ray.origin, inv, ray.t_max);
        const ChildSpan s1 = child_span(n, 1, ray.origin, inv, ray.t_max);
        // The leaves met first, child 0's then child 1's, then the inner children.
        for (int k = 0; k < 2; ++k) {
            if (!(k == 0 ? s0 : s1).hit || !bvh_is_leaf(n, k)) continue;
            for (uint32_t r = n.child[k]; r < n.child[k] + bvh_leaf_size(n, k); ++r) {
                const auto id = static_cast<int>(bvh.references[r]);
                if (id == ray.exclude) continue;
                if (counters) ++counters->triangle_tests;
                if (intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin, ray.dir, 0.0f, ray.t_max))
                    return true;
            }
        }
        const bool in0 = s0.hit && !bvh_is_leaf(n, 0), in1 = s1.hit && !bvh_is_leaf(n, 1);
        if (in0 && in1) {
            // Nearest first: the other waits on the stack.
            const bool first0 = s0.t_in <= s1.t_in;
            stack.push_back(first0 ? n.child[1] : n.child[0]);
            node = first0 ? n.child[0] : n.child[1];
        } else if (in0 || in1) {
            node = in0 ? n.child[0] : n.child[1];
        } else if (!stack.empty()) {
            node = stack.back();
            stack.pop_back();
        } else {
            return false;
        }
    }
}

std::string glsl_bvh_defines(const Bvh& bvh) {
    return fmt::format("#define GS_BVH_STACK {}\n#define GS_BVH_NODES {}\n#define GS_BVH_LEAF {}u\n#define GS_BVH_FAR_SCALE uintBitsToFloat({}u)\n"
                       "#define GS_BVH_FLAT_INVERSE uintBitsToFloat({}u)\n",
                       std::max(bvh.depth, 1), std::max<std::size_t>(bvh.nodes.size(), 1), kBvhLeaf,
                       std::bit_cast<uint32_t>(kBvhFarScale), std::bit_cast<uint32_t>(kBvhFlatInverse));
}

}  // namespace gridshadow
