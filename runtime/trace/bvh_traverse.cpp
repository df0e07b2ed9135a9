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

bool test_leaf(const GridScene& gs, uint32_t first, uint32_t size, const ShadowRay& ray, BvhCounters* counters,
               BvhVisit* visit = nullptr) {
    for (uint32_t r = first; r < first + size; ++r) {
        const auto id = static_cast<int>(gs.bvh.references[r]);
        if (visit) ++visit->references;
        if (id == ray.exclude) continue;
        if (counters) ++counters->triangle_tests;
        if (intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin, ray.dir, 0.0f, ray.t_max)) {
            if (visit) visit->hit = true;
            return true;
        }
    }
    return false;
}

// The 4-wide layout's walk (bvh_traverse.glsl's GS_BVH_WIDTH 4): the leaves met in slot order,
// then the inner children met nearest first, the others pushed farthest first.
bool trace_wide(const GridScene& gs, const ShadowRay& ray, BvhCounters* counters) {
    const Bvh& bvh = gs.bvh;
    const glm::vec3 inv = box_inverse(ray.dir);
    std::vector<uint32_t> stack;
    uint32_t node = 0;
    for (;;) {
        const BvhNode4& n = bvh.wide[node];
        if (counters) ++counters->nodes;
        float t_in[4];
        bool hit[4];
        for (int k = 0; k < 4; ++k)
            hit[k] = segment_meets_box(glm::vec3(n.lo_x[k], n.lo_y[k], n.lo_z[k]), glm::vec3(n.hi_x[k], n.hi_y[k], n.hi_z[k]),
                                       ray.origin, inv, ray.t_max, &t_in[k]);
        for (int k = 0; k < 4; ++k)
            if (hit[k] && (n.count[k] & kBvhLeaf) && test_leaf(gs, n.child[k], n.count[k] & ~kBvhLeaf, ray, counters)) return true;
        int order[4], m = 0;
        for (int k = 0; k < 4; ++k) {
            if (!hit[k] || (n.count[k] & kBvhLeaf)) continue;
            int j = m++;
            for (; j > 0 && t_in[order[j - 1]] > t_in[k]; --j) order[j] = order[j - 1];
            order[j] = k;
        }
        if (m > 0) {
            for (int j = m - 1; j > 0; --j) stack.push_back(n.child[order[j]]);
            node = n.child[order[0]];
        } else if (!stack.empty()) {
            node = stack.back();
            stack.pop_back();
        } else {
            return false;
        }
    }
}

}  // namespace

bool trace_shadow_ray_bvh_cpu(const GridScene& gs, const ShadowRay& ray, BvhCounters* counters, std::vector<BvhVisit>* visits) {
    if (gs.bvh.width() == 4) return trace_wide(gs, ray, counters);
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
        BvhVisit* visit = visits ? &visits->emplace_back() : nullptr;
        for (int k = 0; k < 2; ++k) {
            if (!(k == 0 ? hit0 : hit1) || !bvh_is_leaf(n, k)) continue;
            if (test_leaf(gs, n.child[k], bvh_leaf_size(n, k), ray, counters, visit)) return true;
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
    // A 4-wide node pushes up to three children.
    const int stack = std::max(bvh.depth, 1) * (bvh.width() - 1);
    return fmt::format("#define GS_BVH_STACK {}\n#define GS_BVH_NODES {}\n#define GS_BVH_LEAF {}u\n#define GS_BVH_WIDTH {}\n", stack,
                       std::max<std::size_t>(bvh.width() == 4 ? bvh.wide.size() : bvh.nodes.size(), 1), kBvhLeaf, bvh.width());
}

}  // namespace gridshadow
