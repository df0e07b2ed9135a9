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

}  // namespace

CheckReport check_dump(const FrameDump& d, const CheckOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const FrameImages& f = d.frame;
    const ExactShadowReference ref(d.scene, d.light.directional, glm::dvec3(d.light.value));
    const double scale = offset_scale(d.scene);
    const glm::dvec3 eye(d.eye);
    CheckReport r;
    r.pixels = f.shadow.size();
    r.classes.assign(r.pixels, PixelClass::none);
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
        glm::dvec3 n = glm::normalize(glm::cross(glm::dvec3(tri[1]) - glm::dvec3(tri[0]),
                                                 glm::dvec3(tri[2]) - glm::dvec3(tri[0])));
        if (glm::dot(n, eye - p) < 0.0) n = -n;
        const glm::dvec3 to_light = d.light.directional ? glm::dvec3(d.light.value) : glm::dvec3(d.light.value) - p;
        const double cos_theta = glm::dot(n, glm::normalize(to_light));
        const int side = ref.light_side(t, eye);
        // Grazing light: the float rule and the exact sides may honestly differ.
        const bool grazing = side == 0 || std::abs(cos_theta) < 1e-5;
        if (side < 0) {
            out = ours == 0 ? (grazing ? PixelClass::ambiguous : PixelClass::facing_wrong) : PixelClass::facing_ok;
            return;
        }
        if (ours == 2) {
            out = grazing ? PixelClass::ambiguous : PixelClass::facing_wrong;
            return;
        }
        // Traced: the exact answer at p and at points a band-width above it and around it.
        const double mag = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        const double eps = std::max(opt.relative * mag, opt.scale_fraction * scale);
        const glm::dvec3 helper = std::abs(n.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper)), t2 = glm::cross(n, t1);
        const glm::dvec3 up = p + eps * n;
        // The tracer's own origin, as the shader computes it (the CPU mirror's expressions).
        const glm::vec3 o = visible_point_ray(tri, t, glm::vec3(p), glm::vec3(eye), d.light.value, d.light.directional,
                                              static_cast<float>(scale)).origin;
        // The answer for the surface point is the answer just above it, on the light's side:
        // p itself may sit an ulp below its triangle, where a neighbour legitimately blocks.
        const bool answer = ref.blocked(p + 0.25 * eps * n, t);
        bool stable = !grazing;
        for (const glm::dvec3& q : {glm::dvec3(o), p + 0.5 * eps * n, p + 0.75 * eps * n, up, up + eps * t1,
                                    up - eps * t1, up + eps * t2, up - eps * t2}) {
            if (!stable) break;
            stable = ref.blocked(q, t) == answer;
        }
        if (!stable) out = PixelClass::ambiguous;
        else if (answer) out = ours == 1 ? PixelClass::shadow_ok : PixelClass::hole;
        else out = ours == 0 ? PixelClass::lit_ok : PixelClass::acne;
    });
    std::size_t ours_dark = 0, both_dark = 0;
    for (std::size_t i = 0; i < r.pixels; ++i) {
        const PixelClass c = r.classes[i];
        if (c == PixelClass::none) continue;
        ++r.geometry_pixels;
        r.traced += f.shadow[i] <= 1 || f.shadow[i] == 3;
        r.facing_away += f.shadow[i] == 2;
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
            {"ambiguous_fraction_of_traced", r.traced ? static_cast<double>(r.ambiguous) / r.traced : 0.0},
            {"band", {{"relative", o.relative}, {"scale_fraction", o.scale_fraction},
                      {"rule", "eps = max(relative * |p|_inf, scale_fraction * scene diagonal); the reference answer is the "
                               "exact one at p + eps/4 n (n towards the visible side); ambiguous if it differs at the "
                               "tracer's ray origin, at p + k/4 eps n (k = 2..4) or at p + eps n +- eps t1, +- eps t2"}}},
            {"passed", r.passed()},
            {"seconds", r.seconds}};
}

}  // namespace gridshadow
