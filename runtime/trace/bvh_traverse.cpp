#include "bvh_traverse.hpp"

#include "segment_box.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace gridshadow {
namespace {

// The slab test of child k's box.
bool child_meets(const BvhNode& n, int k, glm::vec3 o, glm::vec3 inv, float t_max, float* t_in) {
    return segment_meets_box(glm::vec3(n.x[2 * k], n.y[2 * k], n.z[2 * k]), glm::vec3(n.x[2 * k + 1], n.y[2 * k + 1], n.z[2 * k + 1]),
                             o, inv, t_max, t_in);
}

}  // namespace

bool trace_shadow_ray_bvh_cpu(const GridScene& gs, const ShadowRay& ray, BvhCounters* counters) {
    const Bvh& bvh = gs.bvh;
    const glm::vec3 inv = box_inverse(ray.dir);
    std::vector<uint32_t> stack;
    stack.reserve(static_cast<std::size_t>(bvh.depth));
    uint32_t node = 0;
    for (;;) {
        const BvhNode& n = bvh.nodes[node];
        if (counters) ++counters->nodes;
        float t0 = 0.0f, t1 = 0.0f;
        const bool hit0 = child_meets(n, 0, ray.origin, inv, ray.t_max, &t0);
        const bool hit1 = child_meets(n, 1, ray.origin, inv, ray.t_max, &t1);
        // The leaves met first, child 0's then child 1's, then the inner children.
        for (int k = 0; k < 2; ++k) {
            if (!(k == 0 ? hit0 : hit1) || !bvh_is_leaf(n, k)) continue;
            for (uint32_t r = n.child[k]; r < n.child[k] + bvh_leaf_size(n, k); ++r) {
                const auto id = static_cast<int>(bvh.references[r]);
                if (id == ray.exclude) continue;
                if (counters) ++counters->triangle_tests;
                if (intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin, ray.dir, 0.0f, ray.t_max))
                    return true;
            }
        }
        const bool in0 = hit0 && !bvh_is_leaf(n, 0), in1 = hit1 && !bvh_is_leaf(n, 1);
        if (in0 && in1) {
            // Nearest first: the other waits on the stack.
            const bool first0 = t0 <= t1;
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
    return fmt::format("#define GS_BVH_STACK {}\n#define GS_BVH_NODES {}\n#define GS_BVH_LEAF {}u\n", std::max(bvh.depth, 1),
                       std::max<std::size_t>(bvh.nodes.size(), 1), kBvhLeaf);
}

}  // namespace gridshadow
