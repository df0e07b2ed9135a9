// beam.glsl: before a pixel samples an area light, its whole beam (the convex hull of its ray
// origin and the light) is tested against the grid (docs/design.md §9). The beam lies in a cone:
// apex the origin, around the axis to the light's centre, its half-angle the light's (a sphere's
// tangent cone, a rectangle's bounding sphere's, the sun's disc), as long as the light is far.
// Every caster the grid lists in cells the cone meets is tested: a caster whose bounding sphere is
// outside the cone, or wholly below the pixel's own plane, cannot meet the beam. None left, and
// the light wholly above that plane: lit, exactly, no sample. The first one left whose triangle
// covers the whole cone, between origin and light: shadowed. Else, or where the scan would take
// more steps than its bound: sampled.
//
// Two passes ask (shadow_renderer.cpp): the pre-pass answers the pixels whose cone misses the grid
// box (gs_beam_quick), the beam pass scans the rest (gs_beam_class), and the tracing pass samples
// only what both left (the stencil keeps whole groups of 8 out of it on llvmpipe, where no branch
// skips work: docs/design.md §8). The scan is one flat loop, a step a triangle, a cell or a piece
// of the cone: nested loops would each run once per entry for every lane.
//
// The cone is widened by kBeamDelta, relatively, and every bounding sphere by kBeamDelta times
// its distance from the apex: far beyond the float error of these tests (a few ulps of the same
// distances), so the answer errs only towards "sampled".

const int kBeamLit = 1;
const int kBeamShadowed = 2;
const int kBeamSampled = 3;
const float kBeamDelta = 1.0 / 4096.0;

// The scan needs cells: GS_BEAM_TEST is defined for grids of more than one cell only (the BVH peer
// and a one-cell grid sample every pixel).
#ifdef GS_BEAM_TEST
struct GsBeam {
    vec3 o;       // apex: the ray origin
    vec3 n;       // the visible side's unit normal
    vec3 a;       // unit axis
    float sin_t;  // the widened half-angle's sine and cosine
    float cos_t;
    float len;    // how far along the axis the light reaches
    int exclude;  // the pixel's own triangle
    vec4 plane;   // its plane texel
    // The origin is higher above the texel's plane (through the pixel's anchor) than twice any
    // triangle strays from its own texel (gs_plane_stray): a caster with the same texel lies
    // below every ray of the beam.
    bool over_coplanar;
};

uniform float gs_plane_stray;  // PackedScene::plane_stray

// Whether triangle (v0, v1, v2) may meet the cone: false where its bounding sphere is wholly
// outside the cone (perp cos - proj sin is at most the distance to the cone's surface), behind the
// apex or beyond the light, or where all three vertices lie below the plane through the origin
// (each height less its float error: the difference's and the dot product's, 4 u of |v - o|_1,
// with room): every ray of the beam rises above that plane wherever the light is wholly above it.
float beam_l1(vec3 d) { return abs(d.x) + abs(d.y) + abs(d.z); }
bool beam_may_meet(GsBeam b, vec3 v0, vec3 v1, vec3 v2) {
    vec3 d0 = v0 - b.o, d1 = v1 - b.o, d2 = v2 - b.o;
    vec3 h = vec3(dot(b.n, d0), dot(b.n, d1), dot(b.n, d2)) + (1.0 / 3000000.0) * vec3(beam_l1(d0), beam_l1(d1), beam_l1(d2));
    if (max(max(h.x, h.y), h.z) < 0.0) return false;
    vec3 s = (v0 + v1 + v2) * (1.0 / 3.0);
    float rho = sqrt(max(max(dot(v0 - s, v0 - s), dot(v1 - s, v1 - s)), dot(v2 - s, v2 - s)));
    vec3 v = s - b.o;
    float proj = dot(v, b.a);
    float perp = length(v - proj * b.a);
    rho += kBeamDelta * (rho + length(v));
    return proj >= -rho && proj <= b.len + rho && perp * b.cos_t - proj * b.sin_t <= rho;
}

// Whether triangle (v0, v1, v2) covers the whole beam: the cone inside each of the three planes
// through the apex and an edge (by more than the widened half-angle), and the light wholly on the
// far side of the triangle's plane.
bool beam_covered_by(GsBeam b, vec3 v0, vec3 v1, vec3 v2) {
    vec3 e[3] = vec3[3](v0 - b.o, v1 - b.o, v2 - b.o);
    for (int k = 0; k < 3; ++k) {
        vec3 m = cross(e[k], e[(k + 1) % 3]);
        if (dot(m, e[(k + 2) % 3]) < 0.0) m = -m;
        float lm = length(m);
        if (!(dot(m, b.a) > (b.sin_t + kBeamDelta) * lm)) return false;
    }
    vec3 nt = cross(v1 - v0, v2 - v0);
    float ln = length(nt);
    if (!(ln > 0.0)) return false;
    nt /= ln;
    float side_o = dot(nt, b.o - v0);
    if (side_o < 0.0) nt = -nt;  // nt towards the origin's side
    float margin = kBeamDelta * (b.len + length(b.o - v0));
    if (u_area_shape == kLightSun) return -dot(nt, b.a) > b.sin_t + kBeamDelta;
    if (u_area_shape == kLightRect) {
        vec3 c0 = u_area_corner, c1 = c0 + u_area_edge_u, c2 = c0 + u_area_edge_v, c3 = c1 + u_area_edge_v;
        return max(max(dot(nt, c0 - v0), dot(nt, c1 - v0)), max(dot(nt, c2 - v0), dot(nt, c3 - v0))) < -margin;
    }
    return dot(nt, u_area_center - v0) < -(sqrt(u_area_radius2) + margin);
}

// Whether a box (centre c, half-diagonal hr) may meet the cone: as beam_may_meet's sphere test.
bool beam_box_may_meet(GsBeam b, vec3 c, float hr) {
    vec3 v = c - b.o;
    float proj = dot(v, b.a);
    float perp = length(v - proj * b.a);
    float rho = hr + kBeamDelta * (hr + length(v));
    return proj >= -rho && proj <= b.len + rho && perp * b.cos_t - proj * b.sin_t <= rho;
}

// The cell range of one level that box [lo, hi] meets, clamped into the level, as its first cell
// and extent; extent 0 where the box misses the level.
void beam_cells(vec3 lo, vec3 hi, vec3 origin, vec3 size, ivec3 res, out ivec3 c_lo, out ivec3 extent) {
    vec3 far_corner = origin + size * vec3(res);
    c_lo = clamp(ivec3(floor((lo - origin) / size)), ivec3(0), res - 1);
    extent = clamp(ivec3(floor((hi - origin) / size)), ivec3(0), res - 1) - c_lo + 1;
    if (any(greaterThan(lo, far_corner)) || any(lessThan(hi, origin))) extent = ivec3(0);
}

ivec3 beam_unflatten(int i, ivec3 extent) { return ivec3(i % extent.x, (i / extent.x) % extent.y, i / (extent.x * extent.y)); }

// The pixel's cone (beam.glsl's head), the part [t_in, t_out] of its axis inside the grid box
// widened by its widest radius, and whether the light is wholly above the pixel's plane. False
// where no cone bounds the beam (the origin at or in the light, a half-space).
bool gs_make_beam(vec3 o, vec3 n, int exclude, out GsBeam b, out bool above, out float t_in, out float t_out) {
    b.o = o;
    b.n = n;
    b.exclude = exclude;
    b.plane = fetch_plane(exclude);
    // The origin's height above the plane through the pixel's anchor with the texel's normal
    // (exact but for its rounding, offset.glsl). A caster with the same texel lies within
    // gs_plane_stray of the texel's plane, as does the anchor: within twice that of this plane.
    float h = gs_plane_residual(o, b.plane.xyz, fetch_anchor(exclude).xyz);
    b.over_coplanar = (dot(n, b.plane.xyz) < 0.0 ? -h : h) * (1.0 - 1.0 / 1048576.0) > 2.0 * gs_plane_stray;
    t_in = 0.0;
    t_out = -1.0;
    float sin_t;
    vec3 lo = gs_grid_origin, hi = gs_grid_origin + gs_grid_cell_size * vec3(gs_grid_res);
    if (u_area_shape == kLightSun) {
        b.a = u_sun_axis;
        sin_t = sqrt(u_sun_one_minus_cos * (2.0 - u_sun_one_minus_cos));
        above = dot(n, b.a) > sin_t * (1.0 + kBeamDelta) + kBeamDelta;
        b.len = length(max(abs(lo - o), abs(hi - o))) * (1.0 + kBeamDelta);
    } else {
        vec3 c = u_area_center;
        float r = sqrt(u_area_radius2);
        if (u_area_shape == kLightRect) {
            r = 0.5 * max(length(u_area_edge_u + u_area_edge_v), length(u_area_edge_u - u_area_edge_v));
            vec3 c0 = u_area_corner, c1 = c0 + u_area_edge_u, c2 = c0 + u_area_edge_v, c3 = c1 + u_area_edge_v;
            above = min(min(dot(n, c0 - o), dot(n, c1 - o)), min(dot(n, c2 - o), dot(n, c3 - o))) >
                    kBeamDelta * r + (1.0 / 1048576.0) * (length(c - o) + r);
        }
        vec3 d = c - o;
        float dist = length(d);
        if (!(dist > r * (1.0 + kBeamDelta))) return false;  // the origin at or in the light
        b.a = d / dist;
        sin_t = r / dist;
        if (u_area_shape != kLightRect) above = dot(n, d) > r * (1.0 + kBeamDelta) + (1.0 / 1048576.0) * dist;
        b.len = dist + r;
    }
    b.sin_t = min(sin_t * (1.0 + kBeamDelta), 1.0);
    b.cos_t = sqrt(max(1.0 - b.sin_t * b.sin_t, 0.0));
    if (b.sin_t >= 0.999) return false;  // a half-space: nothing to gain
    float r_max = b.len * (b.sin_t / b.cos_t) * (1.0 + kBeamDelta);
    vec3 inv = safe_inv3(b.a);
    t_out = b.len;
    clip_slab(lo.x - r_max, hi.x + r_max, o.x, inv.x, t_in, t_out);
    clip_slab(lo.y - r_max, hi.y + r_max, o.y, inv.y, t_in, t_out);
    clip_slab(lo.z - r_max, hi.z + r_max, o.z, inv.z, t_in, t_out);
    return true;
}

/// The pre-pass's share of the beam test: kBeamLit where the cone misses the grid box and the light
/// is wholly above the pixel's plane, else kBeamSampled (the beam pass decides).
int gs_beam_quick(vec3 o, vec3 n, int exclude) {
    GsBeam b;
    bool above;
    float t_in, t_out;
    if (!gs_make_beam(o, n, exclude, b, above, t_in, t_out)) return kBeamSampled;
    return above && t_in > t_out ? kBeamLit : kBeamSampled;
}

/// The beam class of a pixel whose shadow rays leave `o`, on the side of unit normal `n` of its
/// triangle `exclude` (above that triangle's plane: the origin's offset): kBeamLit,
/// kBeamShadowed or kBeamSampled.
int gs_beam_class(vec3 o, vec3 n, int exclude) {
    GsBeam b;
    bool above;
    float t_in, t_out;
    if (!gs_make_beam(o, n, exclude, b, above, t_in, t_out)) return kBeamSampled;
    if (t_in > t_out) return above ? kBeamLit : kBeamSampled;
    float tan_t = b.sin_t / b.cos_t;
    // Pieces of the axis about a coarse cell long, each bounded by the box of its far disc swept
    // along it; in each, the coarse cells that box meets; in a leaf cell its list; in a split cell
    // its shared list, then the same again at the fine level over the part of the piece near the
    // sub-grid's box: fine pieces about a fine cell long, the fine cells their boxes meet, their
    // lists. A cell the cone misses is passed without its list.
    float piece = max(max(gs_grid_cell_size.x, gs_grid_cell_size.y), gs_grid_cell_size.z);
    int pieces = clamp(int(ceil((t_out - t_in) / piece)), 1, GS_BEAM_MAX_PIECES);
    float step_t = (t_out - t_in) / float(pieces);
    float coarse_hr = 0.5 * length(gs_grid_cell_size);
    int k = 0;                                 // the next coarse piece
    float piece_a = 0.0, piece_b = 0.0;        // the current one
    ivec3 c_lo = ivec3(0), c_ext = ivec3(0);   // its coarse cells
    int ci = 0, c_count = 0;
    Subgrid g = Subgrid(vec3(0.0), 0, vec3(1.0), ivec3(1), uvec2(0u));
    float fine_hr = 0.0, f_t = 0.0, f_step = 0.0;
    int f_left = 0;                            // fine pieces left in the current split cell
    ivec3 f_lo = ivec3(0), f_ext = ivec3(0);   // the current fine piece's cells
    int fi = 0, f_count = 0;
    int r = 0, r_end = 0;                      // the current list
    int met = -1;                              // the first reference that may meet the beam
    for (int step = 0; step < GS_BEAM_MAX_STEPS; ++step) {
        if (r < r_end) {
            vec4 t0 = fetch_ref_texel(3 * r);
            vec3 v1 = fetch_ref_texel(3 * r + 1).xyz, v2 = fetch_ref_texel(3 * r + 2).xyz;
#ifdef GS_COUNTERS
            ++g_tris_tested;
#endif
            // A triangle whose plane texel is the pixel's own lies within gs_plane_stray of that
            // plane, below the beam where the origin is higher (b.over_coplanar): a coplanar
            // neighbour however far it reaches, which heights measured from the origin cannot tell
            // at the origin's height.
            int id = floatBitsToInt(t0.w);
            if (id != b.exclude && (fetch_plane(id) != b.plane || !b.over_coplanar) && beam_may_meet(b, t0.xyz, v1, v2)) {
                met = r;
                break;
            }
            ++r;
        } else if (fi < f_count) {
            ivec3 fc = f_lo + beam_unflatten(fi, f_ext);
            ++fi;
            uvec2 f = fetch_cell(g.cells_begin + cell_index(fc, g.res));
            bool meets = f.y != 0u && beam_box_may_meet(b, g.origin + (vec3(fc) + 0.5) * g.cell_size, fine_hr);
            r = int(f.x);
            r_end = meets ? r + int(f.y) : r;
        } else if (f_left > 0) {
            float ta = f_t, tb = f_t + f_step;
            f_t = tb;
            --f_left;
            float rad = tb * tan_t * (1.0 + kBeamDelta) + kBeamDelta * tb;
            vec3 pa = o + ta * b.a, pb = o + tb * b.a;
            beam_cells(min(pa, pb) - vec3(rad), max(pa, pb) + vec3(rad), g.origin, g.cell_size, g.res, f_lo, f_ext);
            fi = 0;
            f_count = f_ext.x * f_ext.y * f_ext.z;
        } else if (ci < c_count) {
            ivec3 cc = c_lo + beam_unflatten(ci, c_ext);
            ++ci;
#ifdef GS_COUNTERS
            ++g_cells_visited;
#endif
            uvec2 c = fetch_cell(cell_index(cc, gs_grid_res));
            bool meets = c.y != 0u && beam_box_may_meet(b, gs_grid_origin + (vec3(cc) + 0.5) * gs_grid_cell_size, coarse_hr);
            r = int(c.x);
            r_end = meets ? r + int(c.y) : r;
#if GS_HAS_FINE
            if (meets && (c.y & GS_SUBGRID_FLAG) != 0u) {
                g = fetch_subgrid(int(c.x));
                r = int(g.shared_list.x);
                r_end = r + int(g.shared_list.y);
                // The piece's axis near the sub-grid's box: within the cone's radius of it.
                vec3 box_far = g.origin + g.cell_size * vec3(g.res);
                float rad = piece_b * tan_t * (1.0 + kBeamDelta) + kBeamDelta * piece_b;
                float fa = piece_a, fb = piece_b;
                vec3 inv = safe_inv3(b.a);
                clip_slab(g.origin.x - rad, box_far.x + rad, o.x, inv.x, fa, fb);
                clip_slab(g.origin.y - rad, box_far.y + rad, o.y, inv.y, fa, fb);
                clip_slab(g.origin.z - rad, box_far.z + rad, o.z, inv.z, fa, fb);
                fine_hr = 0.5 * length(g.cell_size);
                float fine = min(min(g.cell_size.x, g.cell_size.y), g.cell_size.z);
                f_left = fa <= fb ? clamp(int(ceil((fb - fa) / fine)), 1, GS_BEAM_MAX_PIECES) : 0;
                f_step = (fb - fa) / float(max(f_left, 1));
                f_t = fa;
                // Whatever is left when the last fine piece ends rounds up to the piece's end.
                f_step *= 1.0 + kBeamDelta;
            }
#endif
        } else if (k < pieces) {
            piece_a = t_in + float(k) * step_t;
            piece_b = k + 1 == pieces ? t_out : piece_a + step_t;
            float rad = piece_b * tan_t * (1.0 + kBeamDelta) + kBeamDelta * piece_b;
            vec3 pa = o + piece_a * b.a, pb = o + piece_b * b.a;
            beam_cells(min(pa, pb) - vec3(rad), max(pa, pb) + vec3(rad), gs_grid_origin, gs_grid_cell_size, gs_grid_res,
                       c_lo, c_ext);
            ci = 0;
            c_count = c_ext.x * c_ext.y * c_ext.z;
            ++k;
        } else {
            return above ? kBeamLit : kBeamSampled;
        }
    }
    if (met >= 0) {
        vec3 v0 = fetch_ref_texel(3 * met).xyz, v1 = fetch_ref_texel(3 * met + 1).xyz, v2 = fetch_ref_texel(3 * met + 2).xyz;
        if (beam_covered_by(b, v0, v1, v2)) return kBeamShadowed;
    }
    return kBeamSampled;  // the scan's bound
}
#endif
