#include "soft_shadow_check.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "exact_shadow.hpp"
#include "light_samples.hpp"

namespace gridshadow {
namespace {

// The cosine below which a sample or a rim point counts as grazing its pixel's plane: the float
// rule and the exact side may honestly differ there (as for a point light: shadow_check.cpp).
constexpr double kGrazing = 1e-5;

// Two unit vectors orthogonal to unit `a` and to each other.
std::pair<glm::dvec3, glm::dvec3> basis(const glm::dvec3& a) {
    const glm::dvec3 helper = std::abs(a.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 b1 = glm::normalize(glm::cross(a, helper));
    return {b1, glm::cross(a, b1)};
}

// How far apart two floats are, in ulps of the larger (0 when their bits are equal).
double ulps_apart(float a, float b) {
    uint32_t ua = 0, ub = 0;
    std::memcpy(&ua, &a, 4);
    std::memcpy(&ub, &b, 4);
    if (ua == ub) return 0.0;
    if (std::isnan(a) || std::isnan(b)) return INFINITY;
    return std::abs(double(a) - double(b)) / float_ulp(std::max(std::abs(double(a)), std::abs(double(b))));
}

// Points on the rim of the light as seen from o: the beam's boundary. A segment (or, for the sun,
// a direction) each: `directional` tells which.
std::vector<glm::dvec3> rim_points(const Light& light, const glm::dvec3& o, int count) {
    std::vector<glm::dvec3> out;
    const double two_pi = 2.0 * std::numbers::pi;
    if (light.shape == LightShape::rect) {
        const glm::dvec3 c0(light.value), u(light.edge_u), v(light.edge_v);
        const int per_edge = std::max(1, count / 4);
        const std::array<std::pair<glm::dvec3, glm::dvec3>, 4> edges{
            {{c0, u}, {c0 + u, v}, {c0 + u + v, -u}, {c0 + v, -v}}};
        for (const auto& [start, along] : edges)
            for (int j = 0; j < per_edge; ++j) out.push_back(start + (static_cast<double>(j) / per_edge) * along);
        return out;
    }
    glm::dvec3 a;
    double sin_t = 0.0, length = 1.0;
    if (light.shape == LightShape::sun) {
        a = glm::normalize(glm::dvec3(light.value));
        sin_t = std::sin(static_cast<double>(light.radius));
    } else {
        const glm::dvec3 d = glm::dvec3(light.value) - o;
        const double dist = glm::length(d), r = light.radius;
        if (!(dist > r)) return out;
        a = d / dist;
        sin_t = r / dist;
        length = std::sqrt(dist * dist - r * r);
    }
    const double cos_t = std::sqrt(1.0 - sin_t * sin_t);
    const auto [b1, b2] = basis(a);
    for (int j = 0; j < count; ++j) {
        const double phi = two_pi * j / count;
        const glm::dvec3 w = cos_t * a + sin_t * (std::cos(phi) * b1 + std::sin(phi) * b2);
        out.push_back(light.shape == LightShape::sun ? w : o + length * w);
    }
    return out;
}

// The visible side's unit normal of the triangle pixel i shows (towards the eye).
glm::dvec3 visible_normal(const FrameDump& d, std::size_t i) {
    const Triangle& tri = d.scene.triangles[static_cast<std::size_t>(d.frame.triangle[i])];
    const glm::dvec3 v0(tri[0]), p(d.frame.position[3 * i], d.frame.position[3 * i + 1], d.frame.position[3 * i + 2]);
    glm::dvec3 n = glm::normalize(glm::cross(glm::dvec3(tri[1]) - v0, glm::dvec3(tri[2]) - v0));
    return glm::dot(n, glm::dvec3(d.eye) - p) < 0.0 ? -n : n;
}

// The pixel's seed from its dump index (row 0 the top row; gl_FragCoord's y counts from the bottom).
uint32_t dump_pixel_seed(const FrameImages& f, std::size_t i) {
    return pixel_seed(static_cast<int>(i % static_cast<std::size_t>(f.width)),
                      f.height - 1 - static_cast<int>(i / static_cast<std::size_t>(f.width)));
}

}  // namespace

std::vector<uint16_t> exact_soft_visibility(const FrameDump& d, int samples, int first_sample) {
    const FrameImages& f = d.frame;
    const bool sun = d.light.shape == LightShape::sun;
    const AreaLightParams params = area_light_params(d.light);
    const ExactShadowReference ref(d.scene, d.light.directional, glm::dvec3(d.light.center()));
    std::vector<uint16_t> out(f.shadow.size(), 0);
    tbb::parallel_for(std::size_t{0}, f.shadow.size(), [&](std::size_t i) {
        const int t = f.triangle[i];
        const uint8_t code = f.shadow[i];
        if (t < 0 || (code != 0 && code != 1 && code != 4)) return;
        const glm::dvec3 n = visible_normal(d, i);
        const glm::vec3 of(f.ray[4 * i], f.ray[4 * i + 1], f.ray[4 * i + 2]);
        if (!std::isfinite(of.x) || !std::isfinite(of.y) || !std::isfinite(of.z)) return;  // no origin: nothing traced
        const glm::dvec3 o(of);
        const uint32_t seed = dump_pixel_seed(f, i);
        unsigned count = 0;
        for (int k = 0; k < samples; ++k) {
            const glm::dvec3 dir(light_sample(params, of, sample_uv(seed, static_cast<uint32_t>(first_sample + k))).dir);
            if (glm::dot(n, glm::normalize(dir)) < kGrazing) continue;
            count += sun ? !ref.ray_blocked(o, dir, t) : !ref.segment_blocked(o, o + dir, t);
        }
        out[i] = static_cast<uint16_t>(std::min(count, 65535u));
    });
    return out;
}

SoftCheckReport check_soft_dump(const FrameDump& d, const SoftCheckOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const FrameImages& f = d.frame;
    const bool sun = d.light.shape == LightShape::sun;
    const AreaLightParams params = area_light_params(d.light);
    // The facing rule is the centre's (shade.frag): the reference's light is the centre.
    const ExactShadowReference ref(d.scene, d.light.directional, glm::dvec3(d.light.center()));
    const glm::dvec3 eye(d.eye);
    SoftCheckReport r;
    r.samples = d.samples;
    r.first_sample = d.first_sample;
    r.band_ulp = float_ulp(largest_coordinate(d.scene));
    const double diagonal = scene_diagonal(d.scene);
    const double ray_band = opt.base.ray_ulps * r.band_ulp;
    r.pixels = f.shadow.size();
    r.classes.assign(r.pixels, SoftPixelClass::none);
    r.exact_visible.assign(r.pixels, 0);
    struct PixelCounts {
        std::size_t checked = 0, holes = 0, acne = 0, ambiguous = 0;
        uint8_t count_wrong = 0, code_wrong = 0, beam_lit_wrong = 0, beam_shadowed_wrong = 0, first_mismatch = 0;
        uint8_t wrong_side = 0, beyond = 0, outside_band = 0, first_compared = 0;
        double first_ulps = 0.0, abs_error = 0.0, origin_ulps = 0.0;
    };
    std::vector<PixelCounts> counts(r.pixels);
    const int n_samples = d.samples;
    tbb::parallel_for(std::size_t{0}, r.pixels, [&](std::size_t i) {
        const int t = f.triangle[i];
        if (t < 0) return;
        SoftPixelClass& out = r.classes[i];
        PixelCounts& c = counts[i];
        const uint8_t code = f.shadow[i];
        if (code == 3) {
            out = SoftPixelClass::unfinished;
            return;
        }
        const glm::dvec3 p(f.position[3 * i], f.position[3 * i + 1], f.position[3 * i + 2]);
        const glm::dvec3 v0(d.scene.triangles[static_cast<std::size_t>(t)][0]);
        const glm::dvec3 n = visible_normal(d, i);
        const glm::dvec3 centre(d.light.center());
        const glm::dvec3 to_light = d.light.directional ? centre : centre - p;
        const double cos_theta = glm::dot(n, glm::normalize(to_light));
        const int side = ref.light_side(t, eye);
        const bool grazing = side == 0 || std::abs(cos_theta) < kGrazing;
        if (side < 0 || code == 2) {
            const bool agree = (side < 0) == (code == 2);
            out = agree ? SoftPixelClass::facing : (grazing ? SoftPixelClass::ambiguous : SoftPixelClass::facing_wrong);
            return;
        }
        // Samples were due: judge each on the segment the shader traced from its origin.
        const glm::vec3 of(f.ray[4 * i], f.ray[4 * i + 1], f.ray[4 * i + 2]);
        if (!std::isfinite(of.x) || !std::isfinite(of.y) || !std::isfinite(of.z)) {  // no origin recorded: a wrong frame
            c.code_wrong = 1;
            out = SoftPixelClass::wrong;
            return;
        }
        const glm::dvec3 o(of);
        const glm::dvec3 ps = p - glm::dot(n, p - v0) * n;
        c.wrong_side = ref.side_of_plane(t, o) != ref.side_of_plane(t, eye);
        c.beyond = ref.segment_blocked(ps, o, t);
        c.outside_band = glm::length(o - ps) > surface_band(opt.base, r.band_ulp, p, diagonal);
        c.origin_ulps = glm::length(o - ps) / r.band_ulp;
        const uint32_t* words = &f.samples[4 * i];
        const uint32_t ours_visible = words[0], beam = words[1];
        const uint32_t expected_code = ours_visible == static_cast<uint32_t>(n_samples) ? 0u : (ours_visible == 0 ? 1u : 4u);
        c.code_wrong = code != expected_code;
        const uint32_t seed = dump_pixel_seed(f, i);
        // The exact answer for a segment from `from` along `dir` (to from + dir, or a ray for the sun).
        auto unblocked_from = [&](const glm::dvec3& from, const glm::dvec3& dir) {
            return sun ? !ref.ray_blocked(from, dir, t) : !ref.segment_blocked(from, from + dir, t);
        };
        // Whether the exact answer for sample (o, dir) holds with the origin moved by the ray band
        // and the sample point by the light band (6 + 6 probes).
        auto stable = [&](const glm::dvec3& dir, bool answer) {
            const glm::dvec3 u = glm::normalize(dir);
            const auto [s1, s2] = basis(u);
            for (const glm::dvec3& m : {u, -u, s1, -s1, s2, -s2}) {
                if (unblocked_from(o + ray_band * m, dir - ray_band * m) != answer) return false;
                if (sun) continue;
                const glm::dvec3 end = o + dir;
                const double light_band =
                    opt.light_ulps * float_ulp(std::max({std::abs(end.x), std::abs(end.y), std::abs(end.z)}));
                if (unblocked_from(o, dir + light_band * m) != answer) return false;
            }
            return true;
        };
        std::size_t exact_visible = 0, ambiguous = 0;
        bool sample_wrong = false;
        std::vector<std::pair<glm::dvec3, bool>> later;  // samples past the 64 the dump holds
        for (int k = 0; k < n_samples; ++k) {
            const LightSampleRay s = light_sample(params, of, sample_uv(seed, static_cast<uint32_t>(d.first_sample + k)));
            if (k == 0 && !std::isnan(f.sample_ray[4 * i + 3])) {  // traced, not decided by the beam test
                const float regenerated[4] = {s.dir.x, s.dir.y, s.dir.z, s.t_max};
                double worst = 0.0;
                for (int q = 0; q < 4; ++q) worst = std::max(worst, ulps_apart(regenerated[q], f.sample_ray[4 * i + q]));
                c.first_mismatch = worst > 0.0;
                c.first_ulps = worst;
                c.first_compared = 1;
            }
            const glm::dvec3 dir(s.dir);
            const double cs = glm::dot(n, glm::normalize(dir));
            bool exact = false, graze = std::abs(cs) < kGrazing;
            if (cs > 0.0) exact = unblocked_from(o, dir);
            if (k >= 64) {
                later.emplace_back(dir, exact);
                exact_visible += exact;
                continue;
            }
            ++c.checked;
            const bool ours = ((words[2 + k / 32] >> (k % 32)) & 1u) != 0;
            if (ours == exact) {
                exact_visible += exact;
                continue;
            }
            if (graze || (cs > 0.0 && !stable(dir, exact))) {
                ++ambiguous;
                exact_visible += exact;
                continue;
            }
            sample_wrong = true;
            (ours ? c.holes : c.acne) += 1;
            exact_visible += exact;
        }
        // Past the dump's 64 bits only the count tells: its ambiguous samples widen the interval.
        std::size_t ours_known = 0;
        for (int k = 0; k < std::min(n_samples, 64); ++k) ours_known += (words[2 + k / 32] >> (k % 32)) & 1u;
        std::size_t later_exact = 0;
        for (const auto& [dir, exact] : later) later_exact += exact;
        const std::size_t ours_later = ours_visible >= ours_known ? ours_visible - ours_known : 0;
        if (ours_later != later_exact || ours_visible < ours_known) {
            for (const auto& [dir, exact] : later) {
                const double cs = glm::dot(n, glm::normalize(dir));
                if (std::abs(cs) < kGrazing || (cs > 0.0 && !stable(dir, exact))) ++ambiguous;
            }
        }
        // The count: ours within [exact - ambiguous, exact + ambiguous] (each ambiguous sample may
        // go either way).
        const auto lo = exact_visible >= ambiguous ? exact_visible - ambiguous : 0, hi = exact_visible + ambiguous;
        c.count_wrong = ours_visible < lo || ours_visible > hi;
        c.ambiguous = ambiguous;
        c.abs_error = std::abs(double(ours_visible) - double(exact_visible)) / n_samples;
        r.exact_visible[i] = static_cast<uint16_t>(exact_visible);
        // The beam test's answers against the light's rim.
        if (beam == static_cast<uint32_t>(BeamClass::lit) || beam == static_cast<uint32_t>(BeamClass::shadowed)) {
            for (const glm::dvec3& q : rim_points(d.light, o, opt.rim_points)) {
                const glm::dvec3 dir = sun ? q : q - o;
                const double cs = glm::dot(n, glm::normalize(dir));
                if (beam == static_cast<uint32_t>(BeamClass::lit)) {
                    if (cs < -kGrazing || (cs > kGrazing && !unblocked_from(o, dir))) c.beam_lit_wrong = 1;
                } else if (cs > kGrazing && unblocked_from(o, dir)) {
                    c.beam_shadowed_wrong = 1;
                }
            }
        }
        const bool wrong = sample_wrong || c.count_wrong || c.code_wrong || c.beam_lit_wrong || c.beam_shadowed_wrong;
        out = wrong ? SoftPixelClass::wrong : (ambiguous > 0 ? SoftPixelClass::ambiguous : SoftPixelClass::ok);
    });
    for (std::size_t i = 0; i < r.pixels; ++i) {
        const SoftPixelClass k = r.classes[i];
        if (k == SoftPixelClass::none) continue;
        ++r.geometry_pixels;
        r.facing_away += k == SoftPixelClass::facing;
        r.facing_wrong += k == SoftPixelClass::facing_wrong;
        r.unfinished += k == SoftPixelClass::unfinished;
        if (k == SoftPixelClass::facing || k == SoftPixelClass::facing_wrong || k == SoftPixelClass::unfinished) continue;
        if (f.shadow[i] == 2) continue;  // a grazing facing answer (ambiguous): no samples
        const PixelCounts& c = counts[i];
        ++r.sampled_pixels;
        const uint32_t beam = f.samples[4 * i + 1];
        r.beam_lit += beam == static_cast<uint32_t>(BeamClass::lit);
        r.beam_shadowed += beam == static_cast<uint32_t>(BeamClass::shadowed);
        r.sampled += beam == static_cast<uint32_t>(BeamClass::sampled);
        r.samples_checked += c.checked;
        r.sample_holes += c.holes;
        r.sample_acne += c.acne;
        r.samples_ambiguous += c.ambiguous;
        r.count_wrong += c.count_wrong;
        r.code_wrong += c.code_wrong;
        r.beam_lit_wrong += c.beam_lit_wrong;
        r.beam_shadowed_wrong += c.beam_shadowed_wrong;
        r.first_sample_mismatches += c.first_mismatch;
        r.first_samples_compared += c.first_compared;
        r.first_sample_max_ulps = std::max(r.first_sample_max_ulps, c.first_ulps);
        r.origin_wrong_side += c.wrong_side;
        r.origin_beyond_caster += c.beyond;
        r.origin_beyond_band += c.outside_band;
        r.origin_distance_max_ulps = std::max(r.origin_distance_max_ulps, c.origin_ulps);
        r.visibility_abs_error_sum += c.abs_error;
        r.visibility_abs_error_max = std::max(r.visibility_abs_error_max, c.abs_error);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

nlohmann::json soft_check_report_json(const SoftCheckReport& r, const SoftCheckOptions& o) {
    return {{"pixels", r.pixels},
            {"geometry_pixels", r.geometry_pixels},
            {"samples", r.samples},
            {"first_sample", r.first_sample},
            {"sampled_pixels", r.sampled_pixels},
            {"beam_lit", r.beam_lit},
            {"beam_shadowed", r.beam_shadowed},
            {"sampled", r.sampled},
            {"facing_away_pixels", r.facing_away},
            {"facing_rule_wrong", r.facing_wrong},
            {"unfinished", r.unfinished},
            {"samples_checked", r.samples_checked},
            {"sample_holes", r.sample_holes},
            {"sample_acne", r.sample_acne},
            {"samples_ambiguous", r.samples_ambiguous},
            {"count_wrong", r.count_wrong},
            {"code_wrong", r.code_wrong},
            {"beam_lit_wrong", r.beam_lit_wrong},
            {"beam_shadowed_wrong", r.beam_shadowed_wrong},
            {"first_sample_mismatches", r.first_sample_mismatches},
            {"first_samples_compared", r.first_samples_compared},
            {"first_sample_max_ulps", r.first_sample_max_ulps},
            {"origin_wrong_side", r.origin_wrong_side},
            {"origin_beyond_caster", r.origin_beyond_caster},
            {"origin_beyond_band", r.origin_beyond_band},
            {"origin_distance_max_ulps", r.origin_distance_max_ulps},
            {"visibility_mean_abs_error", r.sampled_pixels ? r.visibility_abs_error_sum / r.sampled_pixels : 0.0},
            {"visibility_max_abs_error", r.visibility_abs_error_max},
            {"band",
             {{"surface_ulps", o.base.surface_ulps}, {"ray_ulps", o.base.ray_ulps}, {"light_ulps", o.light_ulps}, {"ulp", r.band_ulp}, {"rim_points", o.rim_points},
              {"rule", "every sample regenerated from the documented sequence (light_samples.hpp) from the dumped origin; "
                       "its segment judged exactly; a wrong answer counts unless the exact answer changes with the origin "
                       "moved by ray_ulps * ulp along or across the segment, or the sample point by light_ulps ulps of its "
                       "own coordinates, or the sample grazes the pixel's plane (|cos| < 1e-5). The count must lie within "
                       "the exact count +- the ambiguous samples; a beam-test answer must hold at rim_points points of the "
                       "light's rim. An origin on the wrong side of its triangle's plane or farther than surface_ulps * ulp "
                       "from its surface point is an error."}}},
            {"passed", r.passed()},
            {"seconds", r.seconds}};
}

}  // namespace gridshadow
