#pragma once
// gridshadow-check's verdict on a --dump: every traced pixel's shadow against the exact CGAL
// reference, with pixels whose exact answer is not stable under a tiny move of the surface point
// set apart as ambiguous, and each wrong answer charged to the walk or to the ray's origin
// (docs/accuracy.md).

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "cpu_traverse.hpp"
#include "frame_dump.hpp"

namespace gridshadow {

/// Per-pixel verdict on the surface. The reference point is p*, the dumped point p projected
/// onto its triangle's plane (in double: within ~2^-50 of it, far below any band here): the
/// surface point the pixel shaded. The reference answer is the exact one just above it, at
/// p* + eps 4^-8 n (n the normal on the visible side): p* itself may lie on a neighbour's edge,
/// where the neighbour legitimately touches it. A traced pixel is ambiguous when that answer
/// differs anywhere the surface point may move: at p* + eps 4^-k n (k = 0..7) or at
/// p* + eps n +- eps t1, +- eps t2 (t1, t2 tangents), or at the traced origin where that lies
/// within eps of p* on the visible side (a point of the band like any other; one beyond it
/// excuses nothing). No probe uses the tracer's own code.
enum class PixelClass : uint8_t {
    none,            ///< no geometry
    lit_ok,          ///< lit by us and by the reference
    shadow_ok,       ///< shadowed (traced) by us and by the reference
    facing_ok,       ///< facing away by our rule and exactly
    hole,            ///< lit by us, shadowed by the reference
    acne,            ///< shadowed by us, lit by the reference
    facing_wrong,    ///< our facing-away rule disagrees with the exact sides of the plane
    ambiguous,       ///< the exact answer changes within the surface band
    unfinished,      ///< a driver's loop cap cut the walk and no resume pass finished it (code 3)
};

/// Where a traced pixel's answer went wrong, judged on the very segment the shader traced
/// (ray_origin.npy, ray_t_max.npy): the walk, given that origin, or the origin itself.
enum class RayClass : uint8_t {
    not_traced,  ///< no ray (no geometry, facing away, unfinished)
    walk_ok,     ///< our answer is the exact one for the traced segment
    walk_wrong,  ///< the exact answer for the traced segment is stable within the ray band and not ours
    walk_ambiguous,  ///< the exact answer for the traced segment changes within the ray band
};

struct CheckReport {
    std::size_t pixels = 0, geometry_pixels = 0, traced = 0, facing_away = 0;
    std::size_t reference_shadowed = 0;  ///< decided pixels the reference darkens (blocked or facing away)
    std::size_t ambiguous = 0, holes = 0, acne = 0, facing_wrong = 0, unfinished = 0;
    std::size_t hole_clusters = 0, largest_hole_cluster = 0, acne_clusters = 0, largest_acne_cluster = 0;
    /// The walk judged on the traced segment, over every traced pixel: answers that differ from
    /// the segment's exact one (lit where blocked: holes; blocked where clear: acne), and
    /// segments whose exact answer is not stable within the ray band.
    std::size_t walk_holes = 0, walk_acne = 0, walk_ambiguous = 0;
    /// Holes and acne of the surface verdict that the walk did not make: the traced segment's
    /// exact answer is already the wrong one, so the origin moved the answer.
    std::size_t origin_holes = 0, origin_acne = 0;
    /// Origins on the wrong side of (or in) their own triangle's plane, and origins a caster
    /// other than their own triangle separates from the exact visible point p*.
    std::size_t origin_wrong_side = 0, origin_beyond_caster = 0;
    /// Origins farther than the surface band from their surface point p*: the tracer promises
    /// every origin inside it (docs/design.md §2 C4), so each one is an error.
    std::size_t origin_beyond_band = 0;
    /// The farthest any traced origin lies from its surface point p*, in ulp(S): what the surface
    /// band must cover for the origin to stay inside it.
    double origin_distance_max_ulps = 0.0;
    double recall = 1.0, precision = 1.0;  ///< of our dark pixels against the reference's, decided pixels
    double seconds = 0.0;
    double largest_coordinate = 0.0;  ///< S: the scene's largest |coordinate|
    double band_ulp = 0.0;            ///< ulp(S) as a float: the unit of the bands
    std::vector<PixelClass> classes;  ///< H*W, row 0 = top
    std::vector<RayClass> rays;       ///< H*W, row 0 = top
    [[nodiscard]] bool passed() const {
        return holes == 0 && acne == 0 && facing_wrong == 0 && unfinished == 0 && walk_holes == 0 && walk_acne == 0 &&
               origin_wrong_side == 0 && origin_beyond_band == 0;
    }
};

struct CheckOptions {
    /// Surface band half-width eps = max(surface_ulps * ulp(S), relative * |p|_inf,
    /// scale_fraction * scene diagonal), ulp(S) the float spacing at the scene's largest
    /// |coordinate| S: how far the visible point may honestly move, its own rounding error plus
    /// the tracer's origin offset (docs/accuracy.md). The other two terms are 0 unless asked for.
    double surface_ulps = 8.0;
    double relative = 0.0;
    double scale_fraction = 0.0;
    /// Ray band: the traced segment's exact answer is stable when it holds with the origin moved
    /// by ray_ulps * ulp(S) along and across the segment (6 probes): the float error of the walk's
    /// watertight test, relative to the origin, is a few ulps of the coordinates it subtracts.
    double ray_ulps = 4.0;
};

/// The surface band's half-width eps at surface point p (CheckOptions: the widest of the three
/// terms); `band_ulp` ulp(S), `diagonal` the scene's.
[[nodiscard]] double surface_band(const CheckOptions& options, double band_ulp, const glm::dvec3& p, double diagonal);

[[nodiscard]] CheckReport check_dump(const FrameDump& dump, const CheckOptions& options = {});

/// S, the scene's largest |coordinate|: the bands are ulps of it.
[[nodiscard]] double largest_coordinate(const SceneGeometry& scene);
/// The float spacing at x (x rounded to float), as a double.
[[nodiscard]] double float_ulp(double x);

[[nodiscard]] nlohmann::json check_report_json(const CheckReport& r, const CheckOptions& options);

}  // namespace gridshadow
