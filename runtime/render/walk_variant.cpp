#include "walk_variant.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "loop_cap.hpp"
#include "resume_passes.hpp"

namespace gridshadow {

WalkVariant decide_walk(const PackedScene& packed, const TwoLevelGrid& grid, const WalkRequest& request) {
    const TraceVariant& t = packed.variant;
    WalkVariant v;
    v.single_cell = request.specialize && t.single_cell;
    v.has_fine = !request.specialize || t.has_fine;
    v.skip_empty_coarse = t.skip_empty_coarse;
    v.jump_empty = request.jump_empty_space && t.jump_empty;
    v.clip = request.clip_to_grid;
    v.skip_empty = request.skip_empty_cells;
    v.focus_big = request.focus ? t.focus_big : 0;
    v.counters = request.counters;
    v.trace = request.trace;
    v.emulate_loop_cap = request.emulate_loop_cap;
    const bool resume = request.resume && request.trace;
    if (resume && request.emulate_loop_cap == 0) {
        GLint major = 0, minor = 0;
        glGetIntegerv(GL_MAJOR_VERSION, &major);
        glGetIntegerv(GL_MINOR_VERSION, &minor);
        if (const std::string why = resume_refusal(t.resume_passes, t.loop_cap, major * 10 + minor); !why.empty())
            throw std::runtime_error(why);
    }
    if (resume && GRIDSHADOW_GLAD_GL_VERSION_4_5)
        v.max_resume_passes = request.emulate_loop_cap > 0
                                  ? std::max(1, resume_passes_needed(walk_loop_bound(grid), request.emulate_loop_cap, true))
                                  : t.resume_passes;
    // Several walks a pixel (an area light's samples) share one invocation's count.
    const bool walks_reach_cap =
        t.loop_cap > 0 && request.walks_per_pixel > 1 &&
        walk_loop_bound(grid).per_group * static_cast<uint64_t>(request.walks_per_pixel) >= static_cast<uint64_t>(t.loop_cap);
    v.notice_cuts_only = v.max_resume_passes == 0 && request.notice_cuts && request.trace &&
                         (t.resume_passes > 0 || walks_reach_cap || request.emulate_loop_cap > 0);
    if (t.bvh) {  // the BVH's walk answers "blocked" where a loop cap ends it: nothing to resume
        v.max_resume_passes = 0;
        v.notice_cuts_only = false;
    }
    return v;
}

std::string WalkVariant::defines() const {
    std::string d = fmt::format(
        "#define GS_SINGLE_CELL {}\n#define GS_HAS_FINE {}\n#define GS_SKIP_EMPTY_COARSE {}\n#define GS_JUMP_EMPTY {}\n"
        "#define GS_CLIP {}\n#define GS_SKIP_EMPTY {}\n#define GS_FOCUS_BIG {}\n#define GS_RESUMABLE {}\n"
        "#define GS_CUT_NOTICE_ONLY {}\n",
        single_cell ? 1 : 0, has_fine ? 1 : 0, skip_empty_coarse ? 1 : 0, jump_empty ? 1 : 0, clip ? 1 : 0,
        skip_empty ? 1 : 0, focus_big, max_resume_passes > 0 || notice_cuts_only ? 1 : 0, notice_cuts_only ? 1 : 0);
    if (max_resume_passes > 0)
        d += fmt::format("#define GS_CUT_COUNTER_BINDING {}\n#define GS_CODE_UNFINISHED {}u\n"
                         "#extension GL_ARB_shader_atomic_counters : require\n"
                         "#extension GL_ARB_shader_image_load_store : require\n",
                         kCutCounterBinding, kCodeUnfinished);
    if (emulate_loop_cap > 0) d += fmt::format("#define GS_EMULATE_LOOP_CAP {}\n", emulate_loop_cap);
    if (counters) d += "#define GS_COUNTERS 1\n";
    if (!trace) d += "#define GS_NO_WALK 1\n";
    return d;
}

TraceSwitches WalkVariant::switches(const FocusBox* focus) const {
    TraceSwitches s;
    s.clip_to_grid = clip;
    s.skip_empty = skip_empty;
    s.jump_empty = jump_empty;
    s.focus = focus_big > 0 ? focus : nullptr;
    return s;
}

}  // namespace gridshadow
