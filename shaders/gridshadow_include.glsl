// gridshadow_include.glsl: what a caller's own shader uses, after the walk's files (GpuGrid::glsl()
// in include/gridshadow/gpu_grid.hpp puts them together: defines, samplers, uniforms, the walk,
// this). shade.frag, the tools' tracing pass, builds its shadow rays with the same functions, so
// the include answers as gridshadow-render does (docs/api.md, "Exactness").

/// The plane of triangle `triangle_id` as the grid stores it: unit normal in xyz, n . x = w.
vec4 gs_triangle_plane(int triangle_id) { return fetch_plane(triangle_id); }

/// The anchor of triangle `triangle_id`: xyz the vertex its plane is measured from, w a bound on
/// how far the stored normal is from the exact one (triangle_anchor(), docs/design.md §2 C4).
vec4 gs_triangle_anchor(int triangle_id) { return fetch_anchor(triangle_id); }

/// Where the view ray eye + s * view_dir meets the plane of triangle `triangle_id`: the point the
/// tools' tracing pass shades for a pixel whose view ray that is (view_dir need not be unit).
vec3 gs_view_ray_point(vec3 eye, vec3 view_dir, int triangle_id) {
    vec4 plane = fetch_plane(triangle_id);
    precise vec3 p = eye + ((plane.w - dot(plane.xyz, eye)) / dot(view_dir, plane.xyz)) * view_dir;
    return p;
}

/// p moved onto the plane of triangle `triangle_id` along its normal (one Newton step, the
/// residual measured from the anchor vertex without rounding error of its own): for a p near
/// the plane (a view-ray point, an interpolated position; anything within 1/16 of its own
/// magnitude), the result is off the exact plane by 0.87 ulp of its coordinates plus the stored
/// normal's tilt, the error gs_shadow_ray's origin offset covers (offset.glsl).
vec3 gs_project_to_plane(vec3 p, int triangle_id) {
    vec3 n = fetch_plane(triangle_id).xyz;
    precise vec3 q = p - gs_plane_residual(p, n, fetch_anchor(triangle_id).xyz) * n;
    return q;
}

/// A shadow ray: origin + t * dir for t in (0, t_max), and the cosine between the shaded side's
/// normal and the direction to the light (<= 0: the side faces away, shadowed by rule).
struct GsShadowRay {
    vec3 origin;
    vec3 dir;
    float t_max;
    float cos_theta;
};

// The shadow ray of q, a point within `tilt` (plus its own rounding) of the plane with unit
// normal `normal`, shaded on the side `side` points to.
GsShadowRay gs_shadow_ray_from(vec3 q, vec3 normal, float tilt, vec3 side, vec3 light, bool directional) {
    vec3 n = dot(normal, side) < 0.0 ? -normal : normal;
    GsShadowRay r;
    r.cos_theta = dot(n, normalize(directional ? light : light - q));
    r.origin = offset_ray_origin(q, n, tilt);
    r.dir = directional ? light : light - r.origin;
    r.t_max = directional ? 3.0e38 : 1.0;
    return r;
}

/// The shadow ray of point q on the plane of triangle `triangle_id` (gs_project_to_plane),
/// shaded on the side `side` points to, towards a point light at `light` or, with
/// `directional`, in direction `light`. Its origin lies strictly on that side, within
/// 3.74 ulp(M) + 2 tilt of the exact plane (M about max|q_i|; tilt nu |q - a|, far below an ulp
/// but on triangles as large as the scene): inside the surface band of 8 ulps of the scene's
/// largest coordinate (docs/accuracy.md, "One band").
GsShadowRay gs_shadow_ray(vec3 q, int triangle_id, vec3 side, vec3 light, bool directional) {
    return gs_shadow_ray_from(q, fetch_plane(triangle_id).xyz, gs_plane_tilt(q, fetch_anchor(triangle_id)), side, light,
                             directional);
}

/// 1 where a caster other than triangle `exclude_id` meets origin + t * dir for some t in
/// (0, t_max), 0 where none does, -1 where the driver's loop cap ended the walk before it knew
/// (llvmpipe: 65,535 iterations; only where GpuGrid::may_cut_walks()). A point light at L is
/// dir = L - origin, t_max = 1; a directional light is dir = towards the light, t_max = 3.0e38.
/// exclude_id -1 excludes nothing.
int gs_occlusion(vec3 origin, vec3 dir, float t_max, int exclude_id) {
    bool blocked;
    if (!shadow_ray_needs_walk(origin, dir, t_max, exclude_id, blocked)) return blocked ? 1 : 0;
#if GS_RESUMABLE
    g_cut = false;
#endif
    if (trace_shadow_ray(origin, dir, t_max, exclude_id)) return 1;
#if GS_RESUMABLE
    if (g_cut) return -1;
#endif
    return 0;
}

/// gs_occlusion(...) != 0: a walk the loop cap cut counts as occluded (a shadow, never a hole).
bool gs_occluded(vec3 origin, vec3 dir, float t_max, int exclude_id) {
    return gs_occlusion(origin, dir, t_max, exclude_id) != 0;
}

/// 1.0 where the light reaches point p of triangle `triangle_id` (its id in the grid: the
/// caller's gl_PrimitiveID plus the draw's first triangle), 0.0 where it is shadowed, including
/// by the facing rule (the side of the triangle that `geometric_normal` points to faces away
/// from the light). p need only be near the triangle's plane (an interpolated position, or
/// gs_view_ray_point for answers bit for bit as the tools'). `light` is the light's position,
/// or with `directional` the direction towards it. 0.5 where the loop cap cut the walk
/// (gs_occlusion -1).
float gs_shadow(vec3 p, vec3 geometric_normal, int triangle_id, vec3 light, bool directional) {
    GsShadowRay r = gs_shadow_ray(gs_project_to_plane(p, triangle_id), triangle_id, geometric_normal, light, directional);
    if (r.cos_theta <= 0.0) return 0.0;
    int o = gs_occlusion(r.origin, r.dir, r.t_max, triangle_id);
    return o == 0 ? 1.0 : (o > 0 ? 0.0 : 0.5);
}
