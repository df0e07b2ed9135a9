// Broken variant (patch of bvh_traverse.glsl, see test::shader_dir_with_patch): a BVH walk that a
// loop cap ended answers "not blocked", as if it had finished. AWalkTheLoopCapEndsAnswersBlocked
// must find holes (segments the mirror finds blocked answered 0).
//-         if (k < total) return true;  // the loop cap ended the tests: a shadow, never a hole
        if (k < total) return false;
//-     return true;  // only where a loop cap ended the walk: a shadow, never a hole
    return false;
