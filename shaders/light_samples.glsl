// light_samples.glsl: where a pixel's shadow samples aim on an area light (docs/design.md §9).
// Sample k of pixel px is point k of a 2D Sobol sequence, Owen-scrambled and index-shuffled with
// the pixel's own seeds (Burley 2020, "Practical hash-based Owen scrambling"), mapped onto the
// light. Integers all the way to (u, v), exact in float (24-bit numerators over 2^24); the map
// onto the light uses +, -, *, / and sqrt only, every expression `precise` and written in one
// order, no driver trigonometry (its precision is unspecified): runtime/trace/light_samples.cpp
// computes the same floats on the CPU, bit for bit where the driver rounds / and sqrt correctly,
// so the checker regenerates each sample without reading it back.

// Light shapes (LightShape in include/gridshadow/view.hpp): what u_area_shape holds.
const int kLightPoint = 0;
const int kLightSphere = 1;
const int kLightRect = 2;
const int kLightSun = 3;

// Wellons' lowbias32: a well-mixing 32-bit hash.
uint gs_hash32(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// A pixel's seed: its samples are decorrelated from its neighbours'.
uint gs_pixel_seed(ivec2 px) { return gs_hash32(uint(px.x) ^ gs_hash32(uint(px.y) + 0x9e3779b9u)); }

// Nested uniform (Owen) scrambling of the bits of x, most significant first: Laine and Karras's
// permutation on the reversed bits (Burley's constants).
uint gs_owen_scramble(uint x, uint seed) {
    x = bitfieldReverse(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return bitfieldReverse(x);
}

// Sobol's second dimension of index i (its generator matrix, the Pascal matrix mod 2, a column per
// bit of i): straight-line code, no loop a driver's loop cap would count.
#define GS_SOBOL_BIT(k, v) y ^= (0u - ((i >> k) & 1u)) & v;
uint gs_sobol_1(uint i) {
    uint y = 0u;
    GS_SOBOL_BIT(0, 0x80000000u) GS_SOBOL_BIT(1, 0xc0000000u) GS_SOBOL_BIT(2, 0xa0000000u) GS_SOBOL_BIT(3, 0xf0000000u)
    GS_SOBOL_BIT(4, 0x88000000u) GS_SOBOL_BIT(5, 0xcc000000u) GS_SOBOL_BIT(6, 0xaa000000u) GS_SOBOL_BIT(7, 0xff000000u)
    GS_SOBOL_BIT(8, 0x80800000u) GS_SOBOL_BIT(9, 0xc0c00000u) GS_SOBOL_BIT(10, 0xa0a00000u) GS_SOBOL_BIT(11, 0xf0f00000u)
    GS_SOBOL_BIT(12, 0x88880000u) GS_SOBOL_BIT(13, 0xcccc0000u) GS_SOBOL_BIT(14, 0xaaaa0000u) GS_SOBOL_BIT(15, 0xffff0000u)
    GS_SOBOL_BIT(16, 0x80008000u) GS_SOBOL_BIT(17, 0xc000c000u) GS_SOBOL_BIT(18, 0xa000a000u) GS_SOBOL_BIT(19, 0xf000f000u)
    GS_SOBOL_BIT(20, 0x88008800u) GS_SOBOL_BIT(21, 0xcc00cc00u) GS_SOBOL_BIT(22, 0xaa00aa00u) GS_SOBOL_BIT(23, 0xff00ff00u)
    GS_SOBOL_BIT(24, 0x80808080u) GS_SOBOL_BIT(25, 0xc0c0c0c0u) GS_SOBOL_BIT(26, 0xa0a0a0a0u) GS_SOBOL_BIT(27, 0xf0f0f0f0u)
    GS_SOBOL_BIT(28, 0x88888888u) GS_SOBOL_BIT(29, 0xccccccccu) GS_SOBOL_BIT(30, 0xaaaaaaaau) GS_SOBOL_BIT(31, 0xffffffffu)
    return y;
}
#undef GS_SOBOL_BIT

/// Sample `index` of the pixel whose seed is `seed`, in [0, 1)^2: the index shuffled, Sobol's
/// first (bit reversal) and second dimensions, each scrambled with a seed of its own.
vec2 gs_sample_uv(uint seed, uint index) {
    uint s = gs_owen_scramble(index, seed);
    uint x = gs_owen_scramble(bitfieldReverse(s), gs_hash32(seed ^ 0xa511e9b3u));
    uint y = gs_owen_scramble(gs_sobol_1(s), gs_hash32(seed ^ 0x63d83595u));
    return vec2(float(x >> 8u), float(y >> 8u)) * (1.0 / 16777216.0);
}

// (cos, sin) of the angle 2 pi v, v in [0, 1): the quadrant from v's integer part of 4 v (exact),
// the rest by Taylor polynomials on [0, pi/2), within about an ulp.
vec2 gs_cos_sin_turn(float v) {
    precise float e = v * 4.0;
    float q = floor(e);
    precise float x = (e - q) * 1.57079637;
    precise float x2 = x * x;
    precise float s = x * (1.0 + x2 * (-0.166666672 + x2 * (0.00833333377 + x2 * (-0.000198412701 +
                      x2 * (2.75573188e-06 + x2 * -2.50521079e-08)))));
    precise float c = 1.0 + x2 * (-0.5 + x2 * (0.0416666679 + x2 * (-0.00138888892 + x2 * (2.48015876e-05 +
                      x2 * (-2.755732e-07 + x2 * 2.08767559e-09)))));
    return q < 0.5 ? vec2(c, s) : (q < 1.5 ? vec2(-s, c) : (q < 2.5 ? vec2(-c, -s) : vec2(s, -c)));
}

/// A direction in the cone around unit axis `a` whose half-angle has 1 - cos = `m`, uniform in
/// solid angle at (u, v): 1 - cos theta = u m, phi = 2 pi v, on Duff et al.'s (2017) basis.
vec3 gs_cone_direction(vec3 a, float m, vec2 uv) {
    precise float omc = uv.x * m;
    precise float sin2 = omc * (2.0 - omc);
    precise float cos_t = 1.0 - omc;
    float sin_t = sqrt(max(sin2, 0.0));
    vec2 cs = gs_cos_sin_turn(uv.y);
    float sgn = a.z >= 0.0 ? 1.0 : -1.0;
    precise float k = -1.0 / (sgn + a.z);
    precise float b = a.x * a.y * k;
    precise vec3 b1 = vec3(1.0 + sgn * a.x * a.x * k, sgn * b, -sgn * a.x);
    precise vec3 b2 = vec3(b, sgn + a.y * a.y * k, -a.y);
    precise vec3 w = cos_t * a + sin_t * (cs.x * b1 + cs.y * b2);
    return w;
}

/// The area light a frame samples (LightSamplerUniforms in runtime/trace/light_samples.hpp sets
/// them): its shape, a sphere's centre and squared radius, a rectangle's corner and edges, the
/// sun's unit direction and 1 - cos of its angular radius.
uniform int u_area_shape;
uniform vec3 u_area_center;
uniform float u_area_radius2;
uniform vec3 u_area_corner, u_area_edge_u, u_area_edge_v;
uniform vec3 u_sun_axis;
uniform float u_sun_one_minus_cos;

/// The shadow segment of sample (u, v) from ray origin o: o + t dir, t in [0, t_max]. A sphere is
/// sampled uniformly in the solid angle it subtends at o and the segment ends where that direction
/// meets it (at its centre where o is inside it); a rectangle uniformly in area; the sun uniformly
/// in the solid angle of its disc (t_max = 3.0e38, as a directional light's).
void gs_light_sample(vec3 o, vec2 uv, out vec3 dir, out float t_max) {
    t_max = 1.0;
    if (u_area_shape == kLightRect) {
        precise vec3 l = u_area_corner + uv.x * u_area_edge_u + uv.y * u_area_edge_v;
        precise vec3 d = l - o;
        dir = d;
    } else if (u_area_shape == kLightSun) {
        dir = gs_cone_direction(u_sun_axis, u_sun_one_minus_cos, uv);
        t_max = 3.0e38;
    } else {
        precise vec3 d = u_area_center - o;
        precise float dist2 = d.x * d.x + d.y * d.y + d.z * d.z;
        precise float sin2_max = u_area_radius2 / dist2;
        if (sin2_max >= 1.0) {
            dir = d;
        } else {
            precise float m = sin2_max / (1.0 + sqrt(1.0 - sin2_max));
            float dist = sqrt(dist2);
            precise vec3 a = d / dist;
            vec3 w = gs_cone_direction(a, m, uv);
            // Where w meets the sphere: wd - sqrt(r^2 - |d - wd w|^2), the distance from the centre
            // to the direction's line taken from the vector (dist2 - wd^2 would cancel).
            precise float wd = w.x * d.x + w.y * d.y + w.z * d.z;
            precise vec3 q = d - wd * w;
            precise float h = u_area_radius2 - (q.x * q.x + q.y * q.y + q.z * q.z);
            precise float t_hit = wd - sqrt(max(h, 0.0));
            precise vec3 s = t_hit * w;
            dir = s;
        }
    }
}
