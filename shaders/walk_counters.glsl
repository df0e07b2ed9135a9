// walk_counters.glsl: what both walks (traverse.glsl, bvh_traverse.glsl) count under GS_COUNTERS
// (cells or, for the BVH, inner nodes visited; triangles tested), and the tests' stand-in for a
// driver's loop cap.
#ifdef GS_COUNTERS
int g_cells_visited = 0;
int g_tris_tested = 0;
#endif

// Tests only (loop_cap.hpp): a per-pixel stand-in for the cap, GS_EMULATE_LOOP_CAP iterations, with
// the driver's rule: a loop whose count is spent ends after the body it is in.
#ifdef GS_EMULATE_LOOP_CAP
int g_loop_budget = GS_EMULATE_LOOP_CAP;
#define GS_LOOP_END if (--g_loop_budget <= 0) break;
#else
#define GS_LOOP_END
#endif
