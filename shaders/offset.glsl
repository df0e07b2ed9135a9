// offset.glsl: the shadow ray's origin, moved from the visible point p (on its triangle's plane,
// shade.frag) along the unit normal n of its visible side by GS_OFFSET_ULPS float ulps of the
// largest magnitude the point's arithmetic involved, max(|p|_inf, |w|), plus the scene's floor
// for its rounded planes (docs/design.md §2 C4): just more than p's own rounding error, so the
// origin is on the visible side of its triangle and no farther from it than that bound needs.
// Never a fixed absolute epsilon, never the scene's extent. Mirrored by offset_ray_origin() in
// runtime/trace/cpu_traverse.cpp.
// The float spacing at m >= 0: the power of two of its exponent times 2^-23 (0 for 0 and denormals).
float gs_ulp(float m) { return intBitsToFloat(floatBitsToInt(m) & 0x7f800000) * (1.0 / 8388608.0); }

vec3 offset_ray_origin(vec3 p, vec3 n, float w, float plane_floor) {
    float m = max(max(abs(p.x), abs(p.y)), max(abs(p.z), abs(w)));
    precise float s = GS_OFFSET_ULPS * gs_ulp(m) + plane_floor;
    precise vec3 o = p + s * n;
    return o;
}
