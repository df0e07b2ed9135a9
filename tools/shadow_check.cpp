#include "shadow_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "cpu_traverse.hpp"
#include "exact_shadow.hpp"

namespace gridshadow {
namespace {

// 4-connected components of the pixels of class `c`: (count, largest).
std::pair<std::size_t, std::size_t> clusters(const std::vector<PixelClass>& classes, int w, int h, PixelClass c) {
    std::vector<uint8_t> seen(classes.size(), 0);
    std::size_t count = 0, largest = 0;
    std::vector<std::size_t> stack;
    for (std::size_t start = 0; start < classes.size(); ++start) {
        if (classes[start] != c || seen[start]) continue;
        ++count;
        std::size_t size = 0;
        stack.push_back(start);
        seen[start] = 1;
        while (!stack.empty()) {
            const std::size_t i = stack.back();
            stack.pop_back();
            ++size;
            const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                const std::size_t j = static_cast<std::size_t>(ny[k]) * w + nx[k];
                if (classes[j] == c && !seen[j]) {
                    seen[j] = 1;
                    stack.push_back(j);
                }
            }
        }
        largest = std::max(largest, size);
    }
    return {count, largest};
}

// The surface probes' heights: eps times 4^-k, k = 0..8.
constexpr double kLowestLift = 1.0 / 65536.0;

}  // namespace

double largest_coordinate(const SceneGeometry& scene) {
    double s = 0.0;
    for (const Triangle& t : scene.triangles)
        for (const glm::vec3& v : t) s = std::max({s, std::abs(double(v.x)), std::abs(double(v.y)), std::abs(double(v.z))});
    return s;
}

double float_ulp(double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(std::nextafter(f, INFINITY)) - static_cast<double>(f);
}

double surface_band(const CheckOptions& opt, double band_ulp, const glm::dvec3& p, double diagonal) {
    const double mag = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return std::max({opt.surface_ulps * band_ulp, opt.relative * mag, opt.scale_fraction * diagonal});
}

CheckReport check_dump(const FrameDump& d, const CheckOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const FrameImages& f = d.frame;
    const ExactShadowReference ref(d.scene, d.light.directional, glm::dvec3(d.light.value));
    const double scale = scene_diagonal(d.scene);
    const glm::dvec3 eye(d.eye);
    CheckReport r;
    r.largest_coordinate = largest_coordinate(d.scene);
    r.band_ulp = float_ulp(r.largest_coordinate);
    const double ray_band = opt.ray_ulps * r.band_ulp;
    r.pixels = f.shadow.size();
    r.classes.assign(r.pixels, PixelClass::none);
    r.rays.assign(r.pixels, RayClass::not_traced);
    std::vector<uint8_t> wrong_side(r.pixels, 0), beyond(r.pixels, 0), outside_band(r.pixels, 0);
    std::vector<double> origin_distance(r.pixels, 0.0);
    tbb::parallel_for(std::size_t{0}, r.pixels, [&](std::size_t i) {
        const int t = f.triangle[i];
        if (t < 0) return;
        PixelClass& out = r.classes[i];
        const uint8_t ours = f.shadow[i];
        if (ours == 3) {  // no answer at all, whatever the reference says
            out = PixelClass::unfinished;
            return;
        }
        const glm::dvec3 p(f.position[3 * i], f.position[3 * i + 1], f.position[3 * i + 2]);
        const Triangle& tri = d.scene.triangles[static_cast<std::size_t>(t)];
        const glm::dvec3 v0(tri[0]);
        glm::dvec3 n = glm::normalize(glm::cross(glm::dvec3(tri[1]) - v0, glm::dvec3(tri[2]) - v0));
        if (glm::dot(n, eye - p) < 0.0) n = -n;
        const glm::dvec3 to_light = d.light.directional ? glm::dvec3(d.light.value) : glm::dvec3(d.light.value) - p;
        const double cos_theta = glm::dot(n, glm::normalize(to_light));
        const int side = ref.light_side(t, eye);
        // The exact surface point the pixel shaded: p projected onto its triangle's plane.
        const glm::dvec3 ps = p - glm::dot(n, p - v0) * n;
        const double eps = surface_band(opt, r.band_ulp, p, scale);
        // Grazing light: the float rule and the exact sides may honestly differ, where the cosine
        // is within the float dot product's reach of 0 or, for a point light, where the light is
        // within the surface band of the plane (the rule decides for a point of the band, and on
        // one side of the light or the other).
        const bool grazing = side == 0 || std::abs(cos_theta) < 1e-5 ||
                             (!d.light.directional && std::abs(glm::dot(n, glm::dvec3(d.light.value) - ps)) <= eps);
        if (side < 0) {
            out = ours == 0 ? (grazing ? PixelClass::ambiguous : PixelClass::facing_wrong) : PixelClass::facing_ok;
            return;
        }
        if (ours == 2) {
            out = grazing ? PixelClass::ambiguous : PixelClass::facing_wrong;
            return;
        }
        // Traced: the exact answer just above p*, where it no longer changes with the height, and
        // at heights up to the band and around it. The ladder of heights reaches far below any
        // origin offset, so a flip between the surface and the band's top is never missed.
        const glm::dvec3 helper = std::abs(n.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper)), t2 = glm::cross(n, t1);
        const glm::dvec3 up = ps + eps * n;
        const bool answer = ref.blocked(ps + kLowestLift * eps * n, t);
        bool stable = !grazing;
        for (double lift = 4.0 * kLowestLift; stable && lift <= 1.0; lift *= 4.0) stable = ref.blocked(ps + lift * eps * n, t) == answer;
        for (const glm::dvec3& q : {up + eps * t1, up - eps * t1, up + eps * t2, up - eps * t2}) {
            if (!stable) break;
            stable = ref.blocked(q, t) == answer;
        }
        if (!stable) out = PixelClass::ambiguous;
        else if (answer) out = ours == 1 ? PixelClass::shadow_ok : PixelClass::hole;
        else out = ours == 0 ? PixelClass::lit_ok : PixelClass::acne;

        // The segment the shader traced, judged exactly: origin + s dir, s in [0, t_max].
        const glm::vec3 of(f.ray[4 * i], f.ray[4 * i + 1], f.ray[4 * i + 2]);
        const float t_max = f.ray[4 * i + 3];
        if (std::isnan(of.x) || std::isnan(t_max)) return;  // no ray (a shadow map's frame)
        const glm::dvec3 o(of);
        // The direction as the shader forms it: one float subtraction per axis, or the sun's.
        const glm::dvec3 dir = d.light.directional ? glm::dvec3(d.light.value) : glm::dvec3(d.light.value - of);
        auto segment_answer = [&](const glm::dvec3& from) {
            return d.light.directional ? ref.ray_blocked(from, dir, t)
                                       : ref.segment_blocked(from, o + static_cast<double>(t_max) * dir, t);
        };
        const bool exact = segment_answer(o);
        const bool blocked_ours = ours == 1;
        RayClass& ray = r.rays[i];
        ray = RayClass::walk_ok;
        if (exact != blocked_ours) {
            // Stable within the ray band, or not: moved along and across the segment.
            const glm::dvec3 u = glm::normalize(dir);
            const glm::dvec3 h2 = std::abs(u.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            const glm::dvec3 s1 = glm::normalize(glm::cross(u, h2)), s2 = glm::cross(u, s1);
            bool ray_stable = true;
            for (const glm::dvec3& q : {o + ray_band * u, o - ray_band * u, o + ray_band * s1, o - ray_band * s1,
                                        o + ray_band * s2, o - ray_band * s2})
                if (ray_stable) ray_stable = segment_answer(q) == exact;
            ray = ray_stable ? RayClass::walk_wrong : RayClass::walk_ambiguous;
        }
        // The origin itself: on the visible side of its own triangle, nothing between it and p*.
        wrong_side[i] = ref.side_of_plane(t, o) != ref.side_of_plane(t, eye);
        beyond[i] = ref.segment_blocked(ps, o, t);
        origin_distance[i] = glm::length(o - ps) / r.band_ulp;
        // The origin is a point of the band too when it lies within it: a different exact answer
        // there shows the answer changes within the band, which the probes' sampling can miss
        // (a sliver's shadow narrower than the band). An origin beyond the band proves nothing.
        outside_band[i] = glm::length(o - ps) > eps;
        const bool in_band = !outside_band[i] && !wrong_side[i];
        if (in_band && exact != answer && out != PixelClass::ambiguous) out = PixelClass::ambiguous;
    });
    std::size_t ours_dark = 0, both_dark = 0;
    for (std::size_t i = 0; i < r.pixels; ++i) {
        const PixelClass c = r.classes[i];
        if (c == PixelClass::none) continue;
        ++r.geometry_pixels;
        r.traced += f.shadow[i] <= 1 || f.shadow[i] == 3;
        r.facing_away += f.shadow[i] == 2;
        r.origin_wrong_side += wrong_side[i];
        r.origin_beyond_caster += beyond[i];
        r.origin_beyond_band += outside_band[i];
        r.origin_distance_max_ulps = std::max(r.origin_distance_max_ulps, origin_distance[i]);
        const RayClass ray = r.rays[i];
        if (ray == RayClass::walk_wrong) (f.shadow[i] == 1 ? r.walk_acne : r.walk_holes) += 1;
        r.walk_ambiguous += ray == RayClass::walk_ambiguous;
        if (c == PixelClass::unfinished) {
            ++r.unfinished;
            continue;
        }
        if (c == PixelClass::ambiguous) {
            ++r.ambiguous;
            continue;
        }
        const bool ref_dark = c == PixelClass::shadow_ok || c == PixelClass::facing_ok || c == PixelClass::hole ||
                              (c == PixelClass::facing_wrong && f.shadow[i] == 0);
        const bool dark = f.shadow[i] != 0;
        r.reference_shadowed += ref_dark;
        ours_dark += dark;
        both_dark += dark && ref_dark;
        r.holes += c == PixelClass::hole;
        r.acne += c == PixelClass::acne;
        r.facing_wrong += c == PixelClass::facing_wrong;
        // A surface error the walk did not make: the segment it was given already answers wrong.
        if (ray == RayClass::walk_ok || ray == RayClass::walk_ambiguous) {
            r.origin_holes += c == PixelClass::hole;
            r.origin_acne += c == PixelClass::acne;
        }
    }
    r.recall = r.reference_shadowed ? static_cast<double>(both_dark) / r.reference_shadowed : 1.0;
    r.precision = ours_dark ? static_cast<double>(both_dark) / ours_dark : 1.0;
    std::tie(r.hole_clusters, r.largest_hole_cluster) = clusters(r.classes, f.width, f.height, PixelClass::hole);
    std::tie(r.acne_clusters, r.largest_acne_cluster) = clusters(r.classes, f.width, f.height, PixelClass::acne);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

nlohmann::json check_report_json(const CheckReport& r, const CheckOptions& o) {
    return {{"pixels", r.pixels},
            {"geometry_pixels", r.geometry_pixels},
            {"traced_pixels", r.traced},
            {"facing_away_pixels", r.facing_away},
            {"reference_shadowed", r.reference_shadowed},
            {"recall", r.recall},
            {"precision", r.precision},
            {"holes", r.holes},
            {"hole_clusters", r.hole_clusters},
            {"largest_hole_cluster", r.largest_hole_cluster},
            {"acne", r.acne},
            {"acne_clusters", r.acne_clusters},
            {"largest_acne_cluster", r.largest_acne_cluster},
            {"facing_rule_wrong", r.facing_wrong},
            {"unfinished", r.unfinished},
            {"ambiguous", r.ambiguous},
            {"walk_holes", r.walk_holes},
            {"walk_acne", r.walk_acne},
            {"walk_ambiguous", r.walk_ambiguous},
            {"origin_holes", r.origin_holes},
            {"origin_acne", r.origin_acne},
            {"origin_wrong_side", r.origin_wrong_side},
            {"origin_beyond_caster", r.origin_beyond_caster},
            {"origin_beyond_band", r.origin_beyond_band},
            {"origin_distance_max_ulps", r.origin_distance_max_ulps},
            {"ambiguous_fraction_of_traced", r.traced ? static_cast<double>(r.ambiguous) / r.traced : 0.0},
            {"band", {{"surface_ulps", o.surface_ulps}, {"relative", o.relative}, {"scale_fraction", o.scale_fraction},
                      {"ray_ulps", o.ray_ulps}, {"largest_coordinate", r.largest_coordinate}, {"ulp", r.band_ulp},
                      {"rule", "surface: eps = max(surface_ulps * ulp, relative * |p|_inf, scale_fraction * scene "
                               "diagonal), ulp the float spacing at the scene's largest |coordinate|; p* = p projected onto "
                               "its triangle's plane; the facing rule is ambiguous where |cos| < 1e-5 or a point light lies within eps of the "
                               "plane; the reference answer is the exact one "
                               "at p* + eps 4^-8 n (n towards the visible side), ambiguous if it differs at p* + eps 4^-k n "
                               "(k = 0..7) or at p* + eps n +- eps t1, +- eps t2. walk: the traced segment (ray_origin, "
                               "ray_t_max) judged exactly; a wrong answer is a walk error unless the exact answer changes "
                               "with the origin moved by ray_ulps * ulp along or across the segment. origin: one farther than eps from p* or not on the "
                               "visible side of its triangle's plane is an error"}}},
            {"passed", r.passed()},
            {"seconds", r.seconds}};
}

}  // namespace gridshadow
