#include "bvh_build.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <fmt/format.h>

namespace gridshadow {
namespace {

// Embree's tree while it builds (its thread-local allocator owns the memory), flattened after.
struct BuildNode {
    bool leaf = false;
    // Inner: up to four children and their boxes. Leaf: the triangle ids.
    unsigned children = 0;
    std::array<BuildNode*, 4> child{nullptr, nullptr, nullptr, nullptr};
    std::array<RTCBounds, 4> box{};
    const uint32_t* ids = nullptr;
    std::size_t count = 0;
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int children, void*) {
    auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), 16)) BuildNode{};
    n->children = std::min(children, 4u);  // maxBranchingFactor 2 or 4
    return n;
}

void set_children(void* node, void** children, unsigned int count, void*) {
    for (unsigned i = 0; i < count && i < 4; ++i) static_cast<BuildNode*>(node)->child[i] = static_cast<BuildNode*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
    for (unsigned i = 0; i < count && i < 4; ++i) static_cast<BuildNode*>(node)->box[i] = *bounds[i];
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
    auto* ids = static_cast<uint32_t*>(rtcThreadLocalAlloc(alloc, std::max<std::size_t>(count, 1) * sizeof(uint32_t), 16));
    for (std::size_t i = 0; i < count; ++i) ids[i] = prims[i].primID;
    auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), 16)) BuildNode{};
    n->leaf = true;
    n->ids = ids;
    n->count = count;
    return n;
}

// A spatial split of a reference: the boxes of the triangle's parts on either side of the plane
// `dim` = `pos`, each within the reference's own box. The parts' corners are computed in double
// and rounded outward to float, so each box contains its part (the walk's boxes stay
// conservative, docs/design.md §2).
void split_primitive(const RTCBuildPrimitive* prim, unsigned int dim, float pos, RTCBounds* left, RTCBounds* right,
                     void* user) {
    const auto& triangles = *static_cast<const std::vector<Triangle>*>(user);
    const Triangle& t = triangles[prim->primID];
    double lo[2][3], hi[2][3];
    for (int s = 0; s < 2; ++s)
        for (int a = 0; a < 3; ++a) {
            lo[s][a] = INFINITY;
            hi[s][a] = -INFINITY;
        }
    // `err`: how far p's coordinates may be from the exact point's.
    auto add = [&](int side, const double p[3], const double err[3]) {
        for (int a = 0; a < 3; ++a) {
            lo[side][a] = std::min(lo[side][a], p[a] - err[a]);
            hi[side][a] = std::max(hi[side][a], p[a] + err[a]);
        }
    };
    const double exact[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
        const glm::vec3& u = t[k];
        const glm::vec3& v = t[(k + 1) % 3];
        const double pu[3] = {u.x, u.y, u.z}, pv[3] = {v.x, v.y, v.z};
        if (pu[dim] <= pos) add(0, pu, exact);
        if (pu[dim] >= pos) add(1, pu, exact);
        if ((pu[dim] < pos && pv[dim] > pos) || (pu[dim] > pos && pv[dim] < pos)) {
            const double s = (pos - pu[dim]) / (pv[dim] - pu[dim]);
            // pu + s (pv - pu) in double: within 4 double ulps of |pu| + |pv| of the exact point.
            double q[3], err[3];
            for (int a = 0; a < 3; ++a) {
                q[a] = pu[a] + s * (pv[a] - pu[a]);
                err[a] = 1e-15 * (std::abs(pu[a]) + std::abs(pv[a]));
            }
            q[dim] = pos;
            err[dim] = 0.0;
            add(0, q, err);
            add(1, q, err);
        }
    }
    const float plo[3] = {prim->lower_x, prim->lower_y, prim->lower_z};
    const float phi[3] = {prim->upper_x, prim->upper_y, prim->upper_z};
    RTCBounds* out[2] = {left, right};
    for (int s = 0; s < 2; ++s) {
        float l[3], h[3];
        for (int a = 0; a < 3; ++a) {
            // The double corner already holds its error; one float step outward covers the
            // conversion's rounding.
            const auto fl = static_cast<float>(lo[s][a]), fh = static_cast<float>(hi[s][a]);
            l[a] = std::max(plo[a], std::nextafter(fl, -INFINITY));
            h[a] = std::min(phi[a], std::nextafter(fh, INFINITY));
            if (a == static_cast<int>(dim)) {
                if (s == 0) h[a] = std::min(h[a], pos);
                else l[a] = std::max(l[a], pos);
            }
            // Inverted only where this side holds nothing of the reference (its triangle's part
            // there lies outside the reference's box, or is a vertex on the plane): then any box
            // inside the reference's serves; the flat one at the plane.
            if (!(l[a] <= h[a])) {
                if (a == static_cast<int>(dim)) l[a] = h[a] = std::clamp(pos, plo[a], phi[a]);
                else l[a] = plo[a], h[a] = phi[a];
            }
        }
        *out[s] = RTCBounds{l[0], l[1], l[2], 0.0f, h[0], h[1], h[2], 0.0f};
    }
}

// Appends leaf `c`'s references; returns the slot's child and count words.
std::pair<uint32_t, uint32_t> append_leaf(Bvh& bvh, const BuildNode* c) {
    const auto first = static_cast<uint32_t>(bvh.references.size());
    bvh.references.insert(bvh.references.end(), c->ids, c->ids + c->count);
    return {first, kBvhLeaf | static_cast<uint32_t>(c->count)};
}

struct Flattener {
    Bvh& bvh;
    // Writes child k of node `at` (its box and what it points to); returns the depth below.
    int child(std::size_t at, int k, const BuildNode* c, const RTCBounds& b) {
        BvhNode& n = bvh.nodes[at];
        n.x[2 * k] = b.lower_x, n.x[2 * k + 1] = b.upper_x;
        n.y[2 * k] = b.lower_y, n.y[2 * k + 1] = b.upper_y;
        n.z[2 * k] = b.lower_z, n.z[2 * k + 1] = b.upper_z;
        if (c->leaf) {
            std::tie(n.child[k], n.count[k]) = append_leaf(bvh, c);
            return 0;
        }
        const std::size_t index = inner(c);
        bvh.nodes[at].child[k] = static_cast<uint32_t>(index);  // `n` may have moved
        bvh.nodes[at].count[k] = 0;
        return bvh_depth_of[index];
    }
    std::vector<int> bvh_depth_of;
    // Appends inner node `c` and, depth first, its subtrees: a node's first child follows it.
    std::size_t inner(const BuildNode* c) {
        const std::size_t at = bvh.nodes.size();
        bvh.nodes.emplace_back();
        bvh_depth_of.push_back(1);
        int d = 0;
        for (int k = 0; k < 2; ++k) d = std::max(d, child(at, k, c->child[static_cast<std::size_t>(k)], c->box[static_cast<std::size_t>(k)]));
        bvh_depth_of[at] = d + 1;
        return at;
    }
};

// The same for the 4-wide layout: slots past a node's children are empty leaves.
struct WideFlattener {
    Bvh& bvh;
    std::vector<int> depth_of;
    int slot(std::size_t at, int k, const BuildNode* c, const RTCBounds& b) {
        BvhNode4& n = bvh.wide[at];
        n.lo_x[k] = b.lower_x, n.hi_x[k] = b.upper_x, n.lo_y[k] = b.lower_y, n.hi_y[k] = b.upper_y;
        n.lo_z[k] = b.lower_z, n.hi_z[k] = b.upper_z;
        if (c->leaf) {
            std::tie(n.child[k], n.count[k]) = append_leaf(bvh, c);
            return 0;
        }
        const std::size_t index = inner(c);
        bvh.wide[at].child[k] = static_cast<uint32_t>(index);
        bvh.wide[at].count[k] = 0;
        return depth_of[index];
    }
    std::size_t inner(const BuildNode* c) {
        const std::size_t at = bvh.wide.size();
        BvhNode4 empty{};
        for (int k = 0; k < 4; ++k) {
            empty.lo_x[k] = empty.lo_y[k] = empty.lo_z[k] = INFINITY;
            empty.hi_x[k] = empty.hi_y[k] = empty.hi_z[k] = -INFINITY;
            empty.count[k] = kBvhLeaf;
        }
        bvh.wide.push_back(empty);
        depth_of.push_back(1);
        int d = 0;
        for (unsigned k = 0; k < c->children; ++k) d = std::max(d, slot(at, static_cast<int>(k), c->child[k], c->box[k]));
        depth_of[at] = d + 1;
        return at;
    }
};

void empty_slot(BvhNode& n, int k) {
    n.x[2 * k] = n.y[2 * k] = n.z[2 * k] = INFINITY;
    n.x[2 * k + 1] = n.y[2 * k + 1] = n.z[2 * k + 1] = -INFINITY;
    n.child[k] = 0;
    n.count[k] = kBvhLeaf;
}

}  // namespace

Bvh build_bvh(const SceneGeometry& scene, const BvhBuildOptions& options, double* seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<RTCBuildPrimitive> prims;
    for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
        if (!scene.caster[i]) continue;
        const Triangle& t = scene.triangles[i];
        const glm::vec3 lo = glm::min(glm::min(t[0], t[1]), t[2]), hi = glm::max(glm::max(t[0], t[1]), t[2]);
        prims.push_back({lo.x, lo.y, lo.z, 0u, hi.x, hi.y, hi.z, static_cast<unsigned>(i)});
    }
    Bvh bvh;
    bvh.nodes.emplace_back();
    empty_slot(bvh.nodes[0], 0);
    empty_slot(bvh.nodes[0], 1);
    bvh.depth = 1;
    if (!prims.empty()) {
        RTCDevice device = rtcNewDevice(nullptr);
        if (!device) throw std::runtime_error("Embree: rtcNewDevice failed");
        RTCBVH tree = rtcNewBVH(device);
        const std::size_t count = prims.size();
        // Spatial splits need room for the references they add.
        if (options.spatial_splits) prims.resize(2 * count);
        RTCBuildArguments a = rtcDefaultBuildArguments();
        a.byteSize = sizeof(a);
        a.buildQuality = options.spatial_splits ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM;
        a.maxBranchingFactor = options.width == 4 ? 4 : 2;
        a.maxDepth = 60;
        a.sahBlockSize = 1;
        a.minLeafSize = 1;
        a.maxLeafSize = std::clamp<uint32_t>(options.max_leaf, 1, kBvhMaxLeaf);
        a.traversalCost = options.traversal_cost;
        a.intersectionCost = options.intersection_cost;
        a.bvh = tree;
        a.primitives = prims.data();
        a.primitiveCount = count;
        a.primitiveArrayCapacity = prims.size();
        a.createNode = create_node;
        a.setNodeChildren = set_children;
        a.setNodeBounds = set_bounds;
        a.createLeaf = create_leaf;
        a.splitPrimitive = options.spatial_splits ? split_primitive : nullptr;
        a.userPtr = const_cast<std::vector<Triangle>*>(&scene.triangles);
        const auto* root = static_cast<const BuildNode*>(rtcBuildBVH(&a));
        if (!root || rtcGetDeviceError(device) != RTC_ERROR_NONE) {
            rtcReleaseBVH(tree);
            rtcReleaseDevice(device);
            throw std::runtime_error("Embree: rtcBuildBVH failed");
        }
        bvh.nodes.clear();
        Flattener f{bvh, {}};
        if (options.width == 4 && !root->leaf) {
            WideFlattener wf{bvh, {}};
            bvh.depth = wf.depth_of[wf.inner(root)];
        } else if (root->leaf) {
            // One leaf: a root whose second slot is empty.
            bvh.nodes.emplace_back();
            RTCBounds b{INFINITY, INFINITY, INFINITY, 0.0f, -INFINITY, -INFINITY, -INFINITY, 0.0f};
            for (uint32_t i = 0; i < root->count; ++i) {
                const Triangle& t = scene.triangles[root->ids[i]];
                for (const glm::vec3& v : t) {
                    b.lower_x = std::min(b.lower_x, v.x), b.lower_y = std::min(b.lower_y, v.y), b.lower_z = std::min(b.lower_z, v.z);
                    b.upper_x = std::max(b.upper_x, v.x), b.upper_y = std::max(b.upper_y, v.y), b.upper_z = std::max(b.upper_z, v.z);
                }
            }
            f.bvh_depth_of.push_back(1);
            (void)f.child(0, 0, root, b);
            empty_slot(bvh.nodes[0], 1);
            bvh.depth = 1;
        } else {
            bvh.depth = f.bvh_depth_of[f.inner(root)];
        }
        rtcReleaseBVH(tree);
        rtcReleaseDevice(device);
    }
    if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return bvh;
}

}  // namespace gridshadow
