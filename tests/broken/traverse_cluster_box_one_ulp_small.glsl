// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): every cluster's box
// one float ulp smaller on every face before the segment is tested against it, so a segment
// meeting a cluster only at its box's faces (an axis-aligned face, a vertex on the box) passes it.
// CatchesAClusterBoxOneUlpSmall must find holes.
//-         if (n > 0 && !segment_meets_box(fetch_ref_texel(box).xyz, fetch_ref_texel(box + 1).xyz, wr.origin, g_box_inv, t_max, t_in)) {
        vec3 box_lo = fetch_ref_texel(box).xyz, box_hi = fetch_ref_texel(box + 1).xyz;
        box_lo = uintBitsToFloat(uvec3(ivec3(floatBitsToUint(box_lo)) + mix(ivec3(1), ivec3(-1), lessThan(box_lo, vec3(0.0)))));
        box_hi = uintBitsToFloat(uvec3(ivec3(floatBitsToUint(box_hi)) + mix(ivec3(-1), ivec3(1), lessThan(box_hi, vec3(0.0)))));
        if (n > 0 && !segment_meets_box(box_lo, box_hi, wr.origin, g_box_inv, t_max, t_in)) {
