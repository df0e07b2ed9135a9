// TEST-ONLY broken variant (never shipped): a fixed absolute epsilon along the normal, as the
// original experiment did. At coordinates of 1e5 it is below one float ulp, so the ray starts
// on the surface and its neighbours shadow it: acne the exact check must find.
vec3 offset_ray_origin(vec3 p, vec3 n, float w, float plane_floor) {
    return p + 1e-4 * n;
}
