#pragma once
#include <cstddef>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

/// True iff the three vertices are collinear (including coincident), decided by CGAL's exact
/// predicate on the float coordinates. Such triangles have no area, can block no ray, and break
/// the exact overlap test, so loaders drop them and count them.
[[nodiscard]] bool is_exactly_degenerate(const Triangle& t);

/// Removes exactly degenerate triangles in place, keeping the order of the rest; returns how many.
std::size_t remove_degenerate(std::vector<Triangle>& tris);

}  // namespace gridshadow
