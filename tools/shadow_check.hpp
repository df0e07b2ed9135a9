#pragma once
// gridshadow-check's verdict on a --dump: every traced pixel's shadow against the exact CGAL
// reference, with pixels whose exact answer is not stable under a tiny move of the surface point
// set apart as ambiguous (README, "Verification").

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "cpu_traverse.hpp"
#include "frame_dump.hpp"

namespace gridshadow {

/// Per-pixel verdict. The surface point p is a float approximation a few ulps off its triangle,
/// so the reference answers for the point just above it: exactly at p + eps/4 n, n the normal on
/// the visible side. A traced pixel is ambiguous when that answer differs at the tracer's own ray
/// origin, at p + k/4 eps n (k = 2..4) or at p + eps n +- eps t1, +- eps t2 (t1, t2 tangents):
/// within that band a correct tracer may answer either way.
enum class PixelClass : uint8_t {
    none,            ///< no geometry
    lit_ok,          ///< lit by us and by the reference
    shadow_ok,       ///< shadowed (traced) by us and by the reference
    facing_ok,       ///< facing away by our rule and exactly
    hole,            ///< lit by us, shadowed by the reference
    acne,            ///< shadowed by us, lit by the reference
    facing_wrong,    ///< our facing-away rule disagrees with the exact sides of the plane
    ambiguous,       ///< the exact answer changes within the ambiguity band
    unfinished,      ///< a driver's loop cap cut the walk and no resume pass finished it (code 3)
};

struct CheckReport {
    std::size_t pixels = 0, geometry_pixels = 0, traced = 0, facing_away = 0;
    std::size_t reference_shadowed = 0;  ///< decided pixels the reference darkens (blocked or facing away)
    std::size_t ambiguous = 0, holes = 0, acne = 0, facing_wrong = 0, unfinished = 0;
    std::size_t hole_clusters = 0, largest_hole_cluster = 0, acne_clusters = 0, largest_acne_cluster = 0;
    double recall = 1.0, precision = 1.0;  ///< of our dark pixels against the reference's, decided pixels
    double seconds = 0.0;
    std::vector<PixelClass> classes;  ///< H*W, row 0 = top
    [[nodiscard]] bool passed() const { return holes == 0 && acne == 0 && facing_wrong == 0 && unfinished == 0; }
};

struct CheckOptions {
    /// Band half-width: max(relative * |p|_inf, scale_fraction * scene diagonal). The tracer
    /// moves its ray origin by at most kOffsetUlps float ulps per axis (<= kOffsetUlps * 2^-23
    /// |p|) or kOffsetNearOrigin of the scene's extent near the origin; the band is twice that.
    double relative = 2.0 * kOffsetUlps / 8388608.0;
    double scale_fraction = 2.0 * kOffsetNearOrigin;
};

[[nodiscard]] CheckReport check_dump(const FrameDump& dump, const CheckOptions& options = {});

[[nodiscard]] nlohmann::json check_report_json(const CheckReport& r, const CheckOptions& options);

}  // namespace gridshadow
