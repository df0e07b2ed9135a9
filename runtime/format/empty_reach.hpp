#pragma once
// How far a walk may jump through empty cells: for each empty cell, the Chebyshev distance (in
// cells of its own level) to the nearest cell that is not empty. A ray in an empty cell at
// distance d crosses only empty cells until it leaves the cube of (2d - 1)^3 cells around it,
// so the DDA jumps to that cube's exit instead of stepping cell by cell (proximity clouds:
// Cohen & Sheffer 1994). Derived from the cells alone: never stored in a .gsg file.

#include <cstdint>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

/// Largest distance kept (one byte per cell; farther cells get this, which only shortens jumps).
inline constexpr uint8_t kMaxEmptyReach = 255;

/// Per entry of g.cells: 0 for a cell with triangles or a sub-grid, else its distance (>= 1) to
/// the nearest such cell of its level (the coarse grid, or its own sub-grid), at most
/// kMaxEmptyReach; cells outside a level count as empty. Exact: two chamfer passes over the
/// 26-neighbourhood give the chessboard distance.
[[nodiscard]] std::vector<uint8_t> compute_empty_reach(const TwoLevelGrid& g);

/// Mean jump radius (reach - 1) over all empty cells from which jumps pay. A jump costs llvmpipe
/// about twice a plain step in every pass of the walk's loops (it runs all lanes through the same
/// code), so it pays only where jumps are long (measured: docs/performance.md).
inline constexpr double kMinMeanJump = 2.0;

/// compute_empty_reach(g) where the grid's empty cells allow a mean jump radius of at least
/// kMinMeanJump, else empty (the walk steps cell by cell; shader variant without jumps).
[[nodiscard]] std::vector<uint8_t> empty_reach_where_it_pays(const TwoLevelGrid& g);

/// Cells the walk may jump over from empty cell `i`: the cube of radius reach - 1 around it is
/// empty. 0 where `g.empty_reach` is not filled in: plain steps.
[[nodiscard]] inline int empty_jump_radius(const TwoLevelGrid& g, std::size_t i) {
    if (i >= g.empty_reach.size() || g.empty_reach[i] == 0) return 0;
    return g.empty_reach[i] - 1;
}

}  // namespace gridshadow
