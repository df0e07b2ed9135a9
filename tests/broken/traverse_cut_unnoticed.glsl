// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): a triangle loop the
// cap ended is taken for a finished one, as every walk was before GS_RESUMABLE: the rest of the
// list is never tested and the segment is reported unblocked. Render.CutWalksResumeExactly,
// Render.LlvmpipeLoopCapIsResumed and Render.LlvmpipeLoopCapIsResumedAcrossCells must see holes.
//- bool cut_short(uvec2 list, int next) { return next < int(list.x) + int(list.y); }
bool cut_short(uvec2 list, int next) { return false; }
