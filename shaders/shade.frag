// shade.frag (the #version line and the generated defines come first): one shadow decision per
// visible pixel, then Lambert + ambient. Outputs the colour and the shadow code that --dump reads
// back: 0 lit, 1 shadowed, 2 facing away from the light (not traced), 3 unfinished (a driver's
// loop cap ended the walk and no resume pass finished it: loop_cap.hpp), 4 penumbra (an area
// light's samples, some blocked and some not), 255 no geometry.
// With GS_NO_WALK (timing only) no ray is traced: every traced pixel is lit.
// With GS_CLASSIFY_PASS it is the pre-pass: it answers every pixel that needs no walk (no
// geometry, facing away, a ray that needs no walk: shadow_ray_needs_walk) and discards the others, which keep
// stencil 1 for the tracing pass (shadow_renderer.cpp).

#if GS_DEPTH_ONLY
// A caller's depth alone (ShadowMask without ids): window depth in [0, 1], unprojected.
uniform sampler2D u_depth;
uniform mat4 u_world_from_clip;
uniform vec2 u_viewport;
uniform float u_depth_quantum;  // the depth texture's step; 0: a float depth (its ulp)
#if GS_DEPTH_NORMALS
uniform sampler2D u_normals;  // the caller's geometric normals, any sign
#endif
vec3 unproject(vec2 window, float depth) {
    precise vec4 h = u_world_from_clip * vec4(window / u_viewport * 2.0 - 1.0, depth * 2.0 - 1.0, 1.0);
    precise vec3 p = h.xyz / h.w;
    return p;
}
#else
uniform isampler2D u_gbuffer_triangle;
#endif
uniform vec3 u_eye;
// The view ray through gl_FragCoord.xy leaves u_eye along u_ray_corner + x u_ray_dx + y u_ray_dy
// (Camera::pixel_rays, the G-buffer's projection).
uniform vec3 u_ray_corner, u_ray_dx, u_ray_dy;
uniform vec4 u_light;  // w = 1: point light at xyz; w = 0: direction towards the light

#if GS_AREA_LIGHT
// An area light's soft shadow (docs/design.md §9): samples u_first_sample .. + u_samples - 1 of
// the pixel's sequence (light_samples.glsl). With GS_BEAM_TEST the pre-pass (GS_CLASSIFY_PASS)
// and the beam pass (GS_BEAM_PASS) answer the pixels the beam test decides (beam.glsl) and
// discard the rest, which the tracing pass samples.
// o_samples: (unblocked samples, beam class or 0 where no ray was traced, bits of samples 0 .. 31
// and 32 .. 63 of this frame, 1 = unblocked). o_sample_ray (recorded frames only): the segment of
// the frame's first sample where the samples were traced, dir and t_max (NaN where the beam test
// answered): what the checker regenerates bit for bit.
uniform int u_samples;
uniform int u_first_sample;
uniform int u_cap_probe;  // 2: the loop that tells whether the driver's loop cap was reached
layout(location = GS_OUT_SAMPLES) out uvec4 o_samples;
layout(location = GS_OUT_SAMPLE_RAY) out vec4 o_sample_ray;
#endif

#if GS_METHOD_SHADOWMAP
uniform sampler2D u_shadow_map;
uniform mat4 u_light_clip_from_world;
uniform float u_shadow_bias;
#if GS_PCSS
// Percentage-closer soft shadows (Fernando 2005), the area light's peer: the map is the light
// centre's; its depths turn into distances along the light's axis through near, far and whether
// it is orthographic (the sun); extent is tan(half the field of view), or half the width.
uniform float u_map_near, u_map_far, u_map_extent;
uniform int u_map_ortho;
uniform float u_pcss_light_size;  // the light's radius (a rectangle's of equal area), or the sun's tan(angle)

float pcss_distance(float depth01) {
    return u_map_ortho != 0 ? u_map_near + depth01 * (u_map_far - u_map_near)
                            : u_map_near * u_map_far / (u_map_far - depth01 * (u_map_far - u_map_near));
}

// How wide the map is, in world units, at distance d from the light.
float pcss_map_width(float d) { return 2.0 * u_map_extent * (u_map_ortho != 0 ? 1.0 : d); }

// A point of the unit disc for tap k (the pixel's light samples' sequence, mapped by area).
vec2 pcss_tap(uint seed, int k) {
    vec2 uv = gs_sample_uv(seed, uint(k));
    return sqrt(uv.x) * gs_cos_sin_turn(uv.y);
}

// The fraction of u_samples filter taps that see past the casters, after a blocker search of as
// many taps over the region of the map where a caster could hide part of the light.
uint pcss_visible(vec3 s, float d_receiver, uint seed) {
    float size = u_pcss_light_size;
    // A caster just past the near plane hides the light from the widest region.
    float search = (u_map_ortho != 0 ? size * (d_receiver - u_map_near) : size * (d_receiver - u_map_near) / d_receiver) /
                   pcss_map_width(u_map_ortho != 0 ? 1.0 : u_map_near);
    float blockers = 0.0, blocker_sum = 0.0;
    for (int k = 0; k < u_samples; ++k) {
        float z = texture(u_shadow_map, s.xy + search * pcss_tap(seed, k)).x;
        if (min(s.z, 1.0) - u_shadow_bias > z) {
            blockers += 1.0;
            blocker_sum += pcss_distance(z);
        }
    }
    if (blockers == 0.0) return uint(u_samples);
    float d_blocker = blocker_sum / blockers;
    // The penumbra's half-width on the receiver, as a light of this size makes it.
    float w = u_map_ortho != 0 ? size * (d_receiver - d_blocker) : size * (d_receiver - d_blocker) / d_blocker;
    float radius = max(w / pcss_map_width(d_receiver), 0.5 / float(textureSize(u_shadow_map, 0).x));
    uint visible = 0u;
    for (int k = 0; k < u_samples; ++k)
        visible += min(s.z, 1.0) - u_shadow_bias > texture(u_shadow_map, s.xy + radius * pcss_tap(seed, k + u_samples)).x ? 0u : 1u;
    return visible;
}
#endif
#endif

// Output locations GS_OUT_*: generated from shadow_renderer.cpp's ShadeOutput (its attachments).
layout(location = GS_OUT_COLOR) out vec4 o_color;
layout(location = GS_OUT_SHADOW) out uint o_shadow;
// The visible point, stored only in frames that record positions (its draw buffer is off in the
// others): what --dump and the checks read, the very point this pass traced from.
layout(location = GS_OUT_POSITION) out vec4 o_position;
// In the same frames: the shadow ray this pass traced, origin and t_max (the segment is
// origin + t dir, t in [0, t_max], dir = light - origin or the light's direction), NaN where no
// ray was traced: what the checker judges the walk on, apart from the origin's own error.
layout(location = GS_OUT_ORIGIN) out vec4 o_origin;
#ifdef GS_COUNTERS
layout(location = GS_OUT_COST) out uvec2 o_cost;
#endif

#ifdef GS_SMOOTH_SHADING
uniform sampler2D u_shading_normal;  // the G-buffer's interpolated corner normals (shading only)
#endif

const vec3 kBackground = vec3(0.16, 0.18, 0.22);
const float kAmbient = 0.18;

#ifdef GS_BASE_COLOR
uniform sampler2D u_base_color;  // RGBA8 per triangle, row-major GS_BASE_COLOR_WIDTH wide
#endif

vec3 albedo(int id) {
#ifdef GS_BASE_COLOR
    return texelFetch(u_base_color, ivec2(id % GS_BASE_COLOR_WIDTH, id / GS_BASE_COLOR_WIDTH), 0).rgb;
#else
    return id < GS_GROUND_BEGIN ? GS_DEFAULT_ALBEDO : GS_GROUND_ALBEDO;
#endif
}

#ifdef GS_SMOOTH_SHADING
// Lambert with the shading normal (octahedral `e`) on the side of the geometric normal `ng` the camera sees.
// The geometric face decides what is lit (the facing rule, the shadow ray); near the terminator,
// where ng just still faces the light, a smooth normal would light the face fully and the
// facets' edge would show as a jagged step. Chiang, Li and Burley (2019, "Taming the shadow
// terminator") scale the term by G = min(1, cos_g / (cos_s · ns·ng)) through the smooth step
// -G³ + G² + G, which reaches 0 with cos_g and is 1 away from the terminator; shadows are
// untouched, so the exact checks stay as they are.
float smooth_lambert(vec2 e, vec3 ng, vec3 p, float cos_g) {
    vec3 to_eye = u_eye - p;
    if (dot(ng, to_eye) < 0.0) ng = -ng;
    if (e.x > 1.5) return cos_g;  // a degenerate triangle's corners: flat
    // gbuffer.frag's octahedral encoding, undone.
    vec3 ns = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    if (ns.z < 0.0) ns.xy = (1.0 - abs(ns.yx)) * vec2(ns.x >= 0.0 ? 1.0 : -1.0, ns.y >= 0.0 ? 1.0 : -1.0);
    ns = normalize(ns);
    if (dot(ns, ng) < 0.0) ns = -ns;  // the seen side, whatever the mesh's winding
    vec3 l = normalize(u_light.w != 0.0 ? u_light.xyz - p : u_light.xyz);
    float cos_s = max(dot(ns, l), 0.0);
#ifdef GS_TERMINATOR_FIX
    float g = min(1.0, max(cos_g, 0.0) / max(cos_s * dot(ns, ng), 1e-12));
    cos_s *= ((-g + 1.0) * g + 1.0) * g;
#endif
    return cos_s;
}
#endif

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
#ifdef GS_RESUME_PASS
    resume_at(px);
#endif
#if GS_DEPTH_ONLY
    float depth = texelFetch(u_depth, px, 0).x;
    int id = depth < 1.0 ? 0 : -1;  // without ids only "geometry or none"
#else
    int id = texelFetch(u_gbuffer_triangle, px, 0).x;
#endif
    o_origin = vec4(uintBitsToFloat(0x7fc00000u));
#if GS_AREA_LIGHT
    o_samples = uvec4(0u);
    o_sample_ray = o_origin;
#endif
    if (id < 0) {
        o_color = vec4(kBackground, 1.0);
        o_shadow = 255u;
#ifdef GS_COUNTERS
        o_cost = uvec2(0u);  // no ray; the attachment is not cleared between frames
#endif
        return;
    }
    bool point = u_light.w != 0.0;
#if GS_DEPTH_ONLY
    // The point the depth says, and how far along the view ray the true surface may be from it:
    // the depth's step (or ulp) four times either side, reprojected, plus the unprojection's own
    // rounding. The point moves that far towards the eye, onto the visible side of whatever
    // surface the depth came from; no triangle is excluded (none is known), and without normals
    // there is no facing rule (a surface turned away shadows itself along the ray).
    vec3 p_depth = unproject(gl_FragCoord.xy, depth);
    float q = 4.0 * max(u_depth_quantum, gs_ulp(depth));
    float reach = length(unproject(gl_FragCoord.xy, min(depth + q, 1.0)) - unproject(gl_FragCoord.xy, max(depth - q, 0.0)));
    float m = max(max(max(abs(p_depth.x), abs(p_depth.y)), abs(p_depth.z)), max(max(abs(u_eye.x), abs(u_eye.y)), abs(u_eye.z)));
    vec3 to_eye = normalize(u_eye - p_depth);
    precise vec3 p = p_depth + (reach + 32.0 * gs_ulp(m)) * to_eye;
#if GS_DEPTH_NORMALS
    vec3 n_surface = normalize(texelFetch(u_normals, px, 0).xyz);
#else
    vec3 n_surface = to_eye;
#endif
    vec4 plane = vec4(n_surface, dot(n_surface, p));
    float tilt = 0.0;  // the point is moved off whatever surface by its reach already
    int exclude = -1;
    o_position = vec4(p_depth, 1.0);
#else
    // The visible point: where the pixel's view ray meets the triangle's plane (one texel: the
    // plane, not three vertices), then one Newton step back onto the plane, measured from the
    // triangle's anchor vertex. The ray's point is off the plane by the division's and the camera
    // distance's rounding; after the step it is off by its coordinates' rounding and the stored
    // normal's tilt only, the bound offset.glsl adds to. The include's functions
    // (gridshadow_include.glsl), so a caller's gs_shadow answers as this pass does.
    vec4 plane = fetch_plane(id);
    precise vec3 d = u_ray_corner + gl_FragCoord.x * u_ray_dx + gl_FragCoord.y * u_ray_dy;
    vec3 p = gs_project_to_plane(gs_view_ray_point(u_eye, d, id), id);
    float tilt = gs_plane_tilt(p, fetch_anchor(id));
    int exclude = id;
    o_position = vec4(p, 1.0);
#endif
    GsShadowRay ray = gs_shadow_ray_from(p, plane.xyz, tilt, u_eye - p, u_light.xyz, !point);  // the side the camera sees
    float cos_theta = ray.cos_theta;
#if GS_DEPTH_ONLY && !GS_DEPTH_NORMALS
    cos_theta = 1.0;
#endif
    uint shadow = 2u;  // the light is behind the visible side: shadowed by rule, not traced
    // The unoccluded shading times the fraction of the light's samples that are unblocked.
    float vis_fraction = 1.0;
#ifdef GS_TRACE_FACING_AWAY
    bool trace = true;  // ablation: trace anyway, keep the rule's answer
#else
    bool trace = cos_theta > 0.0;
#endif
    if (trace) {
#if GS_METHOD_SHADOWMAP
        vec4 q = u_light_clip_from_world * vec4(p, 1.0);
        vec3 s = q.xyz / q.w * 0.5 + 0.5;
        // Outside the map's footprint nothing casts; beyond its far plane a point is behind
        // every caster the map holds, so it compares at depth 1.
        bool inside = q.w > 0.0 && all(greaterThanEqual(s.xy, vec2(0.0))) && all(lessThanEqual(s.xy, vec2(1.0)));
        bool blocked = inside && min(s.z, 1.0) - u_shadow_bias > texture(u_shadow_map, s.xy).x;
        shadow = cos_theta <= 0.0 ? 2u : (blocked ? 1u : 0u);
#if GS_PCSS
        if (cos_theta > 0.0) {
            uint visible = inside ? pcss_visible(s, u_map_ortho != 0 ? u_map_near + s.z * (u_map_far - u_map_near) : q.w,
                                                 gs_pixel_seed(px))
                                  : uint(u_samples);
            shadow = visible == uint(u_samples) ? 0u : (visible == 0u ? 1u : 4u);
            o_samples = uvec4(visible, 0u, 0u, 0u);
            vis_fraction = float(visible) / float(u_samples);
        }
#endif
#else
        vec3 o = ray.origin, dir = ray.dir;
        float t_max = ray.t_max;
        o_origin = vec4(o, t_max);
#ifdef GS_CLASSIFY_PASS
        bool blocked;
#if GS_AREA_LIGHT
        blocked = false;
#else
        if (shadow_ray_needs_walk(o, dir, t_max, exclude, blocked)) discard;
#endif
#elif defined(GS_NO_WALK)
        // Timing floor (RenderSettings::trace_rays): the walk compiled out, the ray it would
        // trace still made (never true: t_max > 0).
        bool blocked = t_max <= 0.0 && o.x == dir.x;
#elif GS_AREA_LIGHT
        bool blocked = false;  // the samples below decide
#else
        bool blocked = trace_shadow_ray(o, dir, t_max, exclude);
#endif
        shadow = cos_theta <= 0.0 ? 2u : (blocked ? 1u : 0u);
#if GS_AREA_LIGHT
        if (shadow == 0u) {
            // The samples: the same origin for all (its offset does not depend on the light), a
            // segment to each sample point; one below the visible side is blocked by the surface.
            vec3 n = dot(plane.xyz, u_eye - p) < 0.0 ? -plane.xyz : plane.xyz;
            uint seed = gs_pixel_seed(px);
#if defined(GS_CLASSIFY_PASS)
            int beam = gs_beam_quick(o, n, exclude);
            if (beam == kBeamSampled) discard;
#elif defined(GS_BEAM_PASS)
            int beam = gs_beam_class(o, n, exclude);
            if (beam == kBeamSampled) discard;
#else
            int beam = kBeamSampled;
#endif
            uint visible = beam == kBeamLit ? uint(u_samples) : 0u;
            uvec2 mask = beam == kBeamLit ? uvec2(u_samples >= 32 ? ~0u : (1u << u_samples) - 1u,
                                                  u_samples >= 64 ? ~0u : (u_samples <= 32 ? 0u : (1u << (u_samples - 32)) - 1u))
                                          : uvec2(0u);
#if !defined(GS_NO_WALK) && !defined(GS_CLASSIFY_PASS) && !defined(GS_BEAM_PASS)
            int k = 0;
            for (; beam == kBeamSampled && k < u_samples; ++k) {
                vec3 s_dir;
                float s_t_max;
                gs_light_sample(o, gs_sample_uv(seed, uint(u_first_sample + k)), s_dir, s_t_max);
                if (k == 0) o_sample_ray = vec4(s_dir, s_t_max);
                bool unblocked = dot(n, s_dir) > 0.0 && !trace_shadow_ray(o, s_dir, s_t_max, exclude);
                if (unblocked) {
                    ++visible;
                    if (k < 32) mask.x |= 1u << k;
                    else if (k < 64) mask.y |= 1u << (k - 32);
                }
                GS_LOOP_END
            }
#if GS_RESUMABLE
            // The loop of samples is a loop the cap ends too: one it ended early is a cut walk.
            if (beam == kBeamSampled && k < u_samples) g_cut = true;
            // And a walk the cap ended can still look finished to its own notice when other walks
            // of the same invocation went before it (measured: the brute grid's samples). The
            // driver's count never comes back once spent, after which every loop runs its body
            // once: a loop of u_cap_probe (2) iterations that runs fewer says the cap was reached
            // somewhere in this invocation, and its samples are not all known.
            int probe = 0;
            for (int q = 0; q < u_cap_probe; ++q) ++probe;
            if (beam == kBeamSampled && probe < u_cap_probe) g_cut = true;
#endif
#elif defined(GS_NO_WALK)
            visible = uint(u_samples);
#endif
            shadow = visible == uint(u_samples) ? 0u : (visible == 0u ? 1u : 4u);
            o_samples = uvec4(visible, uint(beam), mask);
            vis_fraction = float(visible) / float(u_samples);
        }
#endif
#if GS_RESUMABLE
#if !GS_CUT_NOTICE_ONLY
        store_cut(px);
#endif
        if (g_cut) shadow = 3u;
#endif
#endif
    }
    float lit = shadow == 0u || shadow == 4u ? cos_theta : 0.0;
#if defined(GS_SMOOTH_SHADING) && !GS_DEPTH_ONLY
    if (shadow == 0u || shadow == 4u) lit = smooth_lambert(texelFetch(u_shading_normal, px, 0).xy, plane.xyz, p, cos_theta);
#endif
    lit *= vis_fraction;
    o_color = vec4(albedo(id) * (kAmbient + (1.0 - kAmbient) * lit), 1.0);
    o_shadow = shadow;
#ifdef GS_COUNTERS
    o_cost = uvec2(uint(g_cells_visited), uint(g_tris_tested));
#endif
}
