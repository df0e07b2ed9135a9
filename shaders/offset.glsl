// offset.glsl: ray-origin offset along the normal scaled with the coordinates' magnitude
// (Waechter & Binder 2019), never a fixed absolute epsilon (docs/design.md §2 C4). Their constants
// assume a scene of unit size near the origin; `scale` (the scene's extent) carries them to any
// size, so a scene shrunk by 1e-4 gets offsets shrunk alike. Mirrored by offset_ray_origin() in
// runtime/cpu_traverse.cpp.
vec3 offset_ray_origin(vec3 p, vec3 n, float scale) {
    // Constants generated from runtime/cpu_traverse.hpp (GS_OFFSET_*: reciprocals for the zones).
    float origin = scale * (1.0 / GS_OFFSET_ORIGIN_ZONE);
    float float_scale = scale * (1.0 / GS_OFFSET_NEAR_ORIGIN);
    const float int_scale = GS_OFFSET_ULPS;
    ivec3 of_i = ivec3(int_scale * n);
    vec3 p_i = intBitsToFloat(floatBitsToInt(p) + ivec3(p.x < 0.0 ? -of_i.x : of_i.x,
                                                         p.y < 0.0 ? -of_i.y : of_i.y,
                                                         p.z < 0.0 ? -of_i.z : of_i.z));
    precise vec3 near_origin = p + float_scale * n;
    return vec3(abs(p.x) < origin ? near_origin.x : p_i.x,
                abs(p.y) < origin ? near_origin.y : p_i.y,
                abs(p.z) < origin ? near_origin.z : p_i.z);
}
