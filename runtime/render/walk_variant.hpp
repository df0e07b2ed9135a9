#pragma once
// The walk's variant, decided once (docs/design.md §6, "Variants are values"): from what the grid
// and the driver need (TraceVariant, packed with the scene) and what a pass asks (WalkRequest),
// one value gives every GS_* variant define the shaders read and the CPU mirror's switches, so no
// pass re-derives a part of it and the GPU and its mirror cannot walk different variants.

#include <string>

#include <gridshadow/render_settings.hpp>  // WalkRequest

#include "cpu_traverse.hpp"
#include "scene_packing.hpp"

namespace gridshadow {

struct WalkVariant {
    bool single_cell = false;        ///< GS_SINGLE_CELL: one cell, a plain loop
    bool has_fine = false;           ///< GS_HAS_FINE: the fine level's code
    bool skip_empty_coarse = false;  ///< GS_SKIP_EMPTY_COARSE: empty coarse cells in their own loop
    bool jump_empty = false;         ///< GS_JUMP_EMPTY
    bool clip = true;                ///< GS_CLIP
    bool skip_empty = true;          ///< GS_SKIP_EMPTY
    int focus_big = 0;               ///< GS_FOCUS_BIG: big casters the pre-pass tests; 0: no focus test
    /// Resume passes a frame may draw; 0: no resume code (GS_RESUMABLE 0).
    int max_resume_passes = 0;
    /// Cuts noticed but not resumed (GS_RESUMABLE 1 with GS_CUT_NOTICE_ONLY 1: no image, no
    /// counter): where walks can reach the cap and nothing can resume them.
    bool notice_cuts_only = false;
    int emulate_loop_cap = 0;  ///< GS_EMULATE_LOOP_CAP where > 0
    bool counters = false;     ///< GS_COUNTERS
    bool trace = true;         ///< false: GS_NO_WALK

    /// The #define lines of this variant, each written once.
    [[nodiscard]] std::string defines() const;
    /// The CPU mirror's switches for the same walk (`focus`: the scene's box, used where
    /// focus_big > 0).
    [[nodiscard]] TraceSwitches switches(const FocusBox* focus = nullptr) const;
};

/// The variant of `packed` (over `grid`) for `request` in the current context. Throws
/// std::runtime_error (resume_refusal()) where the driver caps loops, the grid's walks can reach
/// the cap, resuming is asked for and the context lacks GL 4.5.
[[nodiscard]] WalkVariant decide_walk(const PackedScene& packed, const TwoLevelGrid& grid, const WalkRequest& request);

}  // namespace gridshadow
