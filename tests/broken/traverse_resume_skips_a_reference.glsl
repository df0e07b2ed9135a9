// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): a resumed walk
// starts one reference after the first one the cut pass did not test, so that triangle is never
// tested. Render.CutWalksResumeExactly must see wrong answers.
//- uvec2 list_from(uvec2 list, int ref) { return ref < 0 ? list : uvec2(uint(ref), list.x + list.y - uint(ref)); }
uvec2 list_from(uvec2 list, int ref) { return ref < 0 ? list : uvec2(uint(ref + 1), list.x + list.y - uint(ref + 1)); }
