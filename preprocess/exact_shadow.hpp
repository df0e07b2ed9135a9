#pragma once
// The exact shadow reference (docs/design.md §2 C5): whether a segment to the light is blocked,
// decided with CGAL's exact predicates over an AABB tree of the casters, never with float
// arithmetic.

#include <memory>

#include <glm/vec3.hpp>

#include "grid.hpp"

namespace gridshadow {

class ExactShadowReference {
public:
    /// `directional`: `light` is the direction towards the light; otherwise its position.
    ExactShadowReference(const SceneGeometry& scene, bool directional, glm::dvec3 light);
    ~ExactShadowReference();
    ExactShadowReference(const ExactShadowReference&) = delete;
    ExactShadowReference& operator=(const ExactShadowReference&) = delete;

    /// True iff a caster other than `exclude` meets the closed segment from `p` to the light (or
    /// the ray from `p` towards a directional light). Thread-safe.
    [[nodiscard]] bool blocked(const glm::dvec3& p, int exclude) const;

    /// True iff a caster other than `exclude` meets the closed segment from `a` to `b`. Thread-safe.
    [[nodiscard]] bool segment_blocked(const glm::dvec3& a, const glm::dvec3& b, int exclude) const;

    /// True iff a caster other than `exclude` meets the ray from `a` along `direction`. Thread-safe.
    [[nodiscard]] bool ray_blocked(const glm::dvec3& a, const glm::dvec3& direction, int exclude) const;

    /// The exact side of triangle `t`'s plane `q` lies on, as CGAL::orientation(v0, v1, v2, q):
    /// -1, 0 (in the plane) or +1.
    [[nodiscard]] int side_of_plane(int t, const glm::dvec3& q) const;

    /// Which sides of triangle `t`'s plane the light and `eye` are on, exactly: -1 opposite
    /// sides (the visible side faces away from the light), +1 the same side, 0 one of them lies
    /// in the plane.
    [[nodiscard]] int light_side(int t, const glm::dvec3& eye) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
