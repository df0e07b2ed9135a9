#pragma once
// Drivers that cap a shader's loops (docs/design.md §8: llvmpipe ends every loop of an invocation
// once all its loops together have iterated 65,535 times, and says nothing). A walk the cap ends
// would answer "unblocked": a hole. Where a grid lets a walk iterate that often, the shaders notice
// each cut (traverse.glsl, GS_RESUMABLE) and resume passes continue the cut walks, each pass a
// fresh invocation with a fresh count (resume_passes.hpp).

#include <cstdint>

#include "grid.hpp"

namespace gridshadow {

/// llvmpipe's and softpipe's cap (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS, Mesa 22.3).
inline constexpr int kGallivmLoopCap = 65535;
/// Pixels one llvmpipe invocation shades at once (256-bit vectors): all iterate while one does.
inline constexpr int kShaderGroupPixels = 8;

/// A pixel's resume state (traverse.glsl) whose x is this: its walk finished (or starts afresh).
inline constexpr uint32_t kResumeFresh = 0xFFFFFFFFu;

/// Upper bounds on the loop iterations traverse.glsl's walk of one segment takes on `grid`,
/// every loop entry counted (a driver runs a loop's body at least once per entry).
struct WalkLoopBound {
    /// One pixel: the sum of the costliest cells one segment can visit (at most
    /// nx + ny + nz + 3 coarse cells; per cell its lists, fine steps and loop entries).
    uint64_t per_pixel = 0;
    /// A group of kShaderGroupPixels pixels walking in lockstep: each coarse step of the group
    /// iterates as long as its costliest cell, and at most every pixel's own bound together.
    uint64_t per_group = 0;
};

[[nodiscard]] WalkLoopBound walk_loop_bound(const TwoLevelGrid& grid);

/// The resume passes a walk of `bound` needs under a cap of `cap` iterations: 0 where no walk
/// can reach the cap, else enough for the worst group (each pass makes at least cap / 5 pixel
/// iterations of progress: a loop entry that iterates for no pixel costs one, at most four per
/// iteration that does), at most kMaxResumePasses. `per_pixel`: the cap counts each pixel's
/// own iterations (the tests' emulation), not its group's.
/// The stencil value counts the rounds (resume_passes.cpp): 8 bits, 1 for the tracing pass.
inline constexpr int kMaxResumePasses = 254;
[[nodiscard]] int resume_passes_needed(const WalkLoopBound& bound, int cap, bool per_pixel = false);

}  // namespace gridshadow
