#pragma once
// Whether a sub-grid's refinement step is refined away (docs/design.md §3: refine until the budget
// is met or subdivision cannot help), decided without assigning the step in full.

#include <cstdint>
#include <span>

#include "grid.hpp"
#include "voxelize.hpp"

namespace gridshadow {

/// True if one vertex position is shared by every triangle in `ids` (not empty): no subdivision
/// can ever separate them, so refining further only spends memory.
[[nodiscard]] bool share_one_point(std::span<const Triangle> tris, std::span<const uint32_t> ids);

/// What a refinement step found: a cell over the budget (`over`), and one of those whose
/// triangles do not all meet at one point (`refine`: a finer step can still help).
struct StepVerdict {
    bool over = false, refine = false;
    bool operator==(const StepVerdict&) const = default;
};

/// The verdict on `level` (`ranges` from candidate_ranges over it and `ids`) without assigning it
/// in full. Only a cell with more candidates than the budget can list more than the budget; one
/// such cell over the budget, its triangles not all through one point, decides the step is
/// refined away. Fullest first, the first one usually does: assigning every step in full spends
/// exact tests on steps that are thrown away (measured: docs/performance.md).
[[nodiscard]] StepVerdict probe_step(const GridLevel& level, float delta, std::span<const Triangle> tris,
                                     std::span<const uint32_t> ids, const CandidateRanges& ranges,
                                     uint32_t budget, const AssignOptions& opt);

/// The same verdict from every cell's exact list: the reference probe_step is tested against.
[[nodiscard]] StepVerdict assess_step(const GridLevel& level, float delta, std::span<const Triangle> tris,
                                      std::span<const uint32_t> ids, const CandidateRanges& ranges,
                                      uint32_t budget, const AssignOptions& opt);

}  // namespace gridshadow
