// TEST-ONLY broken variant (never shipped; a patch of offset.glsl, see
// test::shader_dir_with_patch): a fixed absolute epsilon along the normal, as the original
// experiment did. At coordinates of 1e5 it is below one float ulp, so the ray starts on the
// surface and its neighbours shadow it: acne the exact check must find.
//-     precise float s = GS_OFFSET_ULPS * gs_ulp(m) + tilt;
    precise float s = 1e-4;
