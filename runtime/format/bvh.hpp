#pragma once
// The BVH peer's data (Method::bvh): a binary bounding volume hierarchy over a scene's casters, in
// the layout the GPU reads (docs/design.md §3, "The BVH peer"). Each node holds the boxes of its
// two children, so one fetch of four texels decides both (Aila and Laine 2009); the packer copies
// the nodes into an RGBA32UI array verbatim, so this file is the one definition of that layout.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <gridshadow/view.hpp>

namespace gridshadow {

/// Set in BvhNode::count[k] when child k is a leaf: child[k] is then its first reference and
/// the low bits its reference count (0 for an empty slot, whose box is inverted and meets no ray).
inline constexpr uint32_t kBvhLeaf = 0x80000000u;

/// One inner node: four RGBA32UI texels (floats as their bits).
struct BvhNode {
    float x[4];          ///< bytes 0-15: child 0 lo.x, hi.x, child 1 lo.x, hi.x
    float y[4];          ///< bytes 16-31: the same for y
    float z[4];          ///< bytes 32-47: the same for z
    uint32_t child[2];   ///< bytes 48-55: inner child's node index, or a leaf's first reference
    uint32_t count[2];   ///< bytes 56-63: 0 for an inner child, kBvhLeaf | references for a leaf
};
static_assert(sizeof(BvhNode) == 64);
static_assert(offsetof(BvhNode, child) == 48);
static_assert(offsetof(BvhNode, count) == 56);

/// A 4-wide node (the layout tried beside the binary one, docs/performance.md, "Tried"): the
/// boxes and links of four children, eight RGBA32UI texels. Unused slots are empty leaves.
struct BvhNode4 {
    float lo_x[4], hi_x[4];  ///< bytes 0-31: texels 0 and 1
    float lo_y[4], hi_y[4];  ///< bytes 32-63: texels 2 and 3
    float lo_z[4], hi_z[4];  ///< bytes 64-95: texels 4 and 5
    uint32_t child[4];       ///< bytes 96-111: texel 6
    uint32_t count[4];       ///< bytes 112-127: texel 7, as BvhNode::count
};
static_assert(sizeof(BvhNode4) == 128);
static_assert(offsetof(BvhNode4, child) == 96);

/// Leaves hold at most this many references (the builder's largest leaf; the walk's test loop
/// is bounded by it).
inline constexpr uint32_t kBvhMaxLeaf = 32;

/// A BVH over the casters: node 0 is the root (always an inner node, so a scene of one leaf has
/// an empty second slot). Boxes are conservative: every caster's part listed in a leaf lies in
/// the leaf's box and in every box above it (docs/design.md §2, C2 for the BVH).
struct Bvh {
    std::vector<BvhNode> nodes;
    /// The 4-wide layout instead of `nodes` (BvhBuildOptions::width 4); node 0 the root.
    std::vector<BvhNode4> wide;
    /// Triangle ids, each leaf's contiguous; a triangle split across leaves (spatial splits) is
    /// listed in each.
    std::vector<uint32_t> references;
    /// Inner nodes on the longest path from the root: the traversal stack's size.
    int depth = 0;
    [[nodiscard]] bool empty() const { return nodes.empty() && wide.empty(); }
    /// Children per node: 2, or 4 for the wide layout.
    [[nodiscard]] int width() const { return wide.empty() ? 2 : 4; }
};

/// The box of child k (0 or 1) of `n`.
[[nodiscard]] Bounds bvh_child_box(const BvhNode& n, int k);
/// Whether child k of `n` is a leaf, and its reference count.
[[nodiscard]] inline bool bvh_is_leaf(const BvhNode& n, int k) { return (n.count[k] & kBvhLeaf) != 0; }
[[nodiscard]] inline uint32_t bvh_leaf_size(const BvhNode& n, int k) { return n.count[k] & ~kBvhLeaf; }

}  // namespace gridshadow
