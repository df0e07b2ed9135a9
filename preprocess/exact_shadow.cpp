// CGAL translation unit of the exact shadow reference (AABB tree + exact predicates).
#include "exact_shadow.hpp"

#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace gridshadow {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Tri3 = K::Triangle_3;
using Iterator = std::vector<Tri3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point point(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

struct ExactShadowReference::Impl {
    std::vector<Tri3> triangles;  // casters, in id order
    std::vector<int> ids;         // global id of each
    std::vector<Triangle> all;    // every triangle, for light_side
    Tree tree;
    bool directional;
    glm::dvec3 light;
};

ExactShadowReference::ExactShadowReference(const SceneGeometry& scene, bool directional, glm::dvec3 light)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.directional = directional;
    m.light = light;
    m.all = scene.triangles;
    for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
        if (!scene.caster[i]) continue;
        const Triangle& t = scene.triangles[i];
        m.triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
        m.ids.push_back(static_cast<int>(i));
    }
    m.tree.insert(m.triangles.begin(), m.triangles.end());
    m.tree.build();
}

ExactShadowReference::~ExactShadowReference() = default;

namespace {

// Whether a caster other than `exclude` meets `query` (a segment or a ray), exactly.
template <class Query>
bool any_other(const Tree& tree, const std::vector<Tri3>& triangles, const std::vector<int>& ids, const Query& query,
               int exclude) {
    if (triangles.empty() || !tree.do_intersect(query)) return false;
    std::vector<Tree::Primitive_id> hits;
    tree.all_intersected_primitives(query, std::back_inserter(hits));
    for (const Tree::Primitive_id& h : hits)
        if (ids[static_cast<std::size_t>(h - triangles.begin())] != exclude) return true;
    return false;
}

}  // namespace

bool ExactShadowReference::blocked(const glm::dvec3& p, int exclude) const {
    const Impl& m = *impl_;
    return m.directional ? ray_blocked(p, m.light, exclude) : segment_blocked(p, m.light, exclude);
}

bool ExactShadowReference::segment_blocked(const glm::dvec3& a, const glm::dvec3& b, int exclude) const {
    const Impl& m = *impl_;
    const Point pa(a.x, a.y, a.z), pb(b.x, b.y, b.z);
    if (pa == pb) return false;
    return any_other(m.tree, m.triangles, m.ids, K::Segment_3(pa, pb), exclude);
}

bool ExactShadowReference::ray_blocked(const glm::dvec3& a, const glm::dvec3& direction, int exclude) const {
    const Impl& m = *impl_;
    if (direction == glm::dvec3(0.0)) return false;
    return any_other(m.tree, m.triangles, m.ids,
                     K::Ray_3(Point(a.x, a.y, a.z), K::Vector_3(direction.x, direction.y, direction.z)), exclude);
}

int ExactShadowReference::side_of_plane(int t, const glm::dvec3& q) const {
    const Triangle& tri = impl_->all[static_cast<std::size_t>(t)];
    return static_cast<int>(CGAL::orientation(point(tri[0]), point(tri[1]), point(tri[2]), Point(q.x, q.y, q.z)));
}

int ExactShadowReference::light_side(int t, const glm::dvec3& eye) const {
    const Impl& m = *impl_;
    const Triangle& tri = m.all[static_cast<std::size_t>(t)];
    const Point v0 = point(tri[0]), v1 = point(tri[1]), v2 = point(tri[2]);
    const int eye_side = static_cast<int>(CGAL::orientation(v0, v1, v2, Point(eye.x, eye.y, eye.z)));
    int light_side = 0;
    if (m.directional) {
        // sign((v1 - v0) x (v2 - v0) . d), with exact constructions.
        using E = CGAL::Exact_predicates_exact_constructions_kernel;
        const E::Point_3 e0(tri[0].x, tri[0].y, tri[0].z), e1(tri[1].x, tri[1].y, tri[1].z),
            e2(tri[2].x, tri[2].y, tri[2].z);
        const E::Vector_3 n = CGAL::cross_product(e1 - e0, e2 - e0);
        light_side = static_cast<int>(CGAL::sign(n * E::Vector_3(m.light.x, m.light.y, m.light.z)));
    } else {
        light_side = static_cast<int>(CGAL::orientation(v0, v1, v2, Point(m.light.x, m.light.y, m.light.z)));
    }
    return eye_side * light_side;
}

}  // namespace gridshadow
