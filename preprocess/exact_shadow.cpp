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

bool ExactShadowReference::blocked(const glm::dvec3& p, int exclude) const {
    const Impl& m = *impl_;
    if (m.triangles.empty()) return false;
    const Point a(p.x, p.y, p.z);
    std::vector<Tree::Primitive_id> hits;
    auto any_other = [&](const auto& query) {
        if (!m.tree.do_intersect(query)) return false;
        m.tree.all_intersected_primitives(query, std::back_inserter(hits));
        for (const Tree::Primitive_id& h : hits)
            if (m.ids[static_cast<std::size_t>(h - m.triangles.begin())] != exclude) return true;
        return false;
    };
    if (m.directional) return any_other(K::Ray_3(a, K::Vector_3(m.light.x, m.light.y, m.light.z)));
    const Point l(m.light.x, m.light.y, m.light.z);
    if (a == l) return false;
    return any_other(K::Segment_3(a, l));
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
