#include "degenerate.hpp"

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace gridshadow {

bool is_exactly_degenerate(const Triangle& t) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    auto p = [](const glm::vec3& v) { return K::Point_3(v.x, v.y, v.z); };
    return CGAL::collinear(p(t[0]), p(t[1]), p(t[2]));
}

std::size_t remove_degenerate(std::vector<Triangle>& tris) {
    const auto kept = std::remove_if(tris.begin(), tris.end(), is_exactly_degenerate);
    const auto removed = static_cast<std::size_t>(tris.end() - kept);
    tris.erase(kept, tris.end());
    return removed;
}

}  // namespace gridshadow
