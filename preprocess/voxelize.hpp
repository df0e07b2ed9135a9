#pragma once
// Exact triangle-to-cell assignment (docs/design.md §2 C1): a triangle is listed in a cell iff
// CGAL's exact do_intersect(Triangle_3, Bbox_3) says it touches the cell box enlarged by delta.
// Cheap exact pre-filters decide most pairs without CGAL: the containment tests compare doubles
// that hold the input floats exactly, and the plane test rejects only when its rigorous error bound
// allows, so none of them can disagree with the exact test.

#include <cstdint>
#include <span>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

/// Axis-aligned box in double precision.
struct Box3d {
    double lo[3];
    double hi[3];
};

/// Cell `ijk` of `level` enlarged by `delta`: the box the exact test uses. The corners come from
/// cell_min_corner (the shader's float expression), widened to double, then moved by delta.
[[nodiscard]] Box3d enlarged_cell_box(const GridLevel& level, glm::ivec3 ijk, float delta);

/// CGAL EPICK do_intersect(Triangle_3, Bbox_3), exactly. The triangle must not be degenerate.
[[nodiscard]] bool exact_triangle_box_overlap(const Triangle& t, const Box3d& box);

/// How the pairs a triangle's bounding box could touch were decided.
struct AssignCounters {
    uint64_t candidates = 0;        ///< (triangle, cell) pairs whose bounding boxes overlap
    uint64_t accepted_inside = 0;   ///< accepted: triangle bounding box inside the cell box
    uint64_t accepted_vertex = 0;   ///< accepted: a vertex inside the cell box
    uint64_t rejected_plane = 0;    ///< rejected: the triangle's plane surely misses the box
    uint64_t exact_tests = 0;       ///< decided by CGAL
    uint64_t exact_accepted = 0;    ///< of those, overlapping
    AssignCounters& operator+=(const AssignCounters& o);
};

/// Triangles per cell in compressed-row form: cell c holds ids[begin[c] .. begin[c+1]).
struct CellLists {
    std::vector<uint32_t> begin;  ///< #cells + 1 offsets
    std::vector<uint32_t> ids;    ///< global triangle ids, ascending within each cell
    [[nodiscard]] uint32_t count(std::size_t c) const { return begin[c + 1] - begin[c]; }
};

/// Which pre-filters assign_triangles may use (all on in production; tests switch them off to
/// show each one agrees with the exact test).
struct AssignOptions {
    bool prefilter_inside = true;
    bool prefilter_vertex = true;
    bool prefilter_plane = true;
    bool parallel = true;
};

/// The cells [first, last] per axis whose enlarged boxes a triangle's bounding box overlaps: its
/// candidate cells. Empty when first[0] > last[0].
struct CellRange {
    int32_t first[3], last[3];
    [[nodiscard]] uint64_t cells() const;
};

/// Per triangle of `ids`, its candidate cells in one level: found once per level and shared by
/// the memory plan, a refinement step's probe of its fullest cells and the assignment.
struct CandidateRanges {
    std::vector<CellRange> of;  ///< parallel to ids
    uint64_t pairs = 0;         ///< candidate (triangle, cell) pairs: a bound on those listed
};

/// Bytes CandidateRanges holds per triangle, for memory plans.
constexpr uint64_t kCandidateRangeBytes = sizeof(CellRange);

[[nodiscard]] CandidateRanges candidate_ranges(const GridLevel& level, float delta,
                                               std::span<const Triangle> tris,
                                               std::span<const uint32_t> ids, bool parallel);

/// Candidate triangles per cell of `level`: a bound on how many each cell can list.
[[nodiscard]] std::vector<uint32_t> candidates_per_cell(const GridLevel& level,
                                                        const CandidateRanges& ranges);

/// The triangles of `ids` that cell `cell` of `level` lists, by the same tests as
/// assign_triangles, in the order of `ids`.
[[nodiscard]] std::vector<uint32_t> cell_list(const GridLevel& level, float delta,
                                              std::span<const Triangle> tris,
                                              std::span<const uint32_t> ids, glm::ivec3 cell,
                                              const AssignOptions& opt, AssignCounters& counters);

/// Assigns triangles `ids` (indices into `tris`; `ranges` from candidate_ranges over the same
/// level and ids) to the cells of `level`.
[[nodiscard]] CellLists assign_triangles(const GridLevel& level, float delta,
                                         std::span<const Triangle> tris,
                                         std::span<const uint32_t> ids,
                                         const CandidateRanges& ranges, const AssignOptions& opt,
                                         AssignCounters& counters);

}  // namespace gridshadow
