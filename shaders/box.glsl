// box.glsl: the slab test of a segment against a box, shared by the BVH peer's walk and the
// grid's list clusters; mirrored by segment_meets_box() in runtime/trace/segment_box.cpp. Its far
// t is scaled by GS_BOX_FAR_SCALE (Ize 2013), so a segment that meets a box in exact arithmetic
// meets it in float too.

// Zero components as +-1e-30 first: every t finite and ordered (docs/design.md §2 C2).
float box_inv(float d) { return 1.0 / (abs(d) > 1e-30 ? d : (d < 0.0 ? -1e-30 : 1e-30)); }
vec3 box_inv3(vec3 d) { return vec3(box_inv(d.x), box_inv(d.y), box_inv(d.z)); }

// Whether o + t dir, t in [0, t_max], meets the box [lo, hi] (inv = box_inv3(dir)), and the t
// where it enters.
bool segment_meets_box(vec3 lo, vec3 hi, vec3 o, vec3 inv, float t_max, out float t_in) {
    // Denormal coordinates as 0, whether or not the driver flushes them (segment_box.cpp).
    vec3 smallest = vec3(uintBitsToFloat(0x00800000u));
    o = mix(o, vec3(0.0), lessThan(abs(o), smallest));
    lo = mix(lo, vec3(0.0), lessThan(abs(lo), smallest));
    hi = mix(hi, vec3(0.0), lessThan(abs(hi), smallest));
    bvec3 neg = lessThan(inv, vec3(0.0));
    vec3 near_plane = mix(lo, hi, neg);
    vec3 far_plane = mix(hi, lo, neg);
    precise vec3 t_near = (near_plane - o) * inv;
    precise vec3 t_far = (far_plane - o) * inv;
    // An axis the ray does not move along (its reciprocal clamped): inside the slab for every t,
    // however close to a face o lies (1e30 times 0 would end the slab at t = 0).
    bvec3 flat_axis = greaterThanEqual(abs(inv), vec3(GS_BOX_FLAT_INVERSE));
    bvec3 inside = greaterThanEqual(t_far, vec3(0.0));
    t_far = mix(t_far, vec3(uintBitsToFloat(0x7F800000u)), bvec3(flat_axis.x && inside.x, flat_axis.y && inside.y, flat_axis.z && inside.z));
    t_in = max(max(t_near.x, t_near.y), max(t_near.z, 0.0));
    precise float t_out = min(min(t_far.x, t_far.y), min(t_far.z, t_max)) * GS_BOX_FAR_SCALE;
    return t_in <= t_out;
}
