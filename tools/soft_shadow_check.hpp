#pragma once
// gridshadow-check's verdict on the --dump of an area light's frame (docs/accuracy.md, "Soft
// shadows"): every sample of every pixel regenerated from the documented sequence
// (light_samples.hpp) and judged against the exact CGAL reference, the visibility count against
// the exact count, and each beam-test answer against the light's rim.

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "frame_dump.hpp"
#include "shadow_check.hpp"

namespace gridshadow {

/// Per-pixel verdict of an area light's frame.
enum class SoftPixelClass : uint8_t {
    none,        ///< no geometry
    ok,          ///< every decided sample and the count agree with the reference
    wrong,       ///< a sample, the count, the shadow code or the beam class is wrong
    ambiguous,   ///< right wherever decided, with samples whose exact answer changes within the bands
    facing,      ///< facing away by our rule and exactly
    facing_wrong,
    unfinished,  ///< a loop cap cut a walk (code 3)
};

struct SoftCheckReport {
    std::size_t pixels = 0, geometry_pixels = 0, facing_away = 0, facing_wrong = 0, unfinished = 0;
    std::size_t sampled_pixels = 0;  ///< pixels whose samples were due (codes 0, 1, 4)
    std::size_t beam_lit = 0, beam_shadowed = 0, sampled = 0;  ///< their beam classes
    /// Samples judged one by one (the first 64 of each pixel, whose answers the dump holds), and
    /// how many of them are wrong: unblocked where the segment is blocked (holes) or the other way
    /// round (acne), stable within the bands.
    std::size_t samples_checked = 0, sample_holes = 0, sample_acne = 0;
    /// Samples of all N whose exact answer changes within the bands (either answer is right).
    std::size_t samples_ambiguous = 0;
    /// Pixels whose unblocked count lies outside [exact unblocked, exact unblocked + ambiguous].
    std::size_t count_wrong = 0;
    /// Pixels whose shadow code does not follow from the count (0 all, 1 none, 4 some).
    std::size_t code_wrong = 0;
    /// Beam answers the light's rim refutes: lit with a rim point blocked or below the pixel's
    /// plane, shadowed with a rim point unblocked.
    std::size_t beam_lit_wrong = 0, beam_shadowed_wrong = 0;
    /// The first sample's segment as the dump holds it (pixels whose samples were traced) against
    /// its regeneration: pixels where any of its four floats differ, and the largest difference in
    /// float ulps; and how many pixels were compared.
    std::size_t first_sample_mismatches = 0, first_samples_compared = 0;
    double first_sample_max_ulps = 0.0;
    /// The origins the samples leave from, as the point light's check judges them (shadow_check.hpp:
    /// the same offset): on the wrong side of their triangle, beyond a caster (reported), beyond
    /// the surface band (CheckOptions::surface_ulps; errors, as on the wrong side), and the
    /// farthest in ulp(S).
    std::size_t origin_wrong_side = 0, origin_beyond_caster = 0, origin_beyond_band = 0;
    double origin_distance_max_ulps = 0.0;
    /// |exact visibility - ours| summed over pixels and its largest, as fractions of N.
    double visibility_abs_error_sum = 0.0, visibility_abs_error_max = 0.0;
    int samples = 1, first_sample = 0;
    double seconds = 0.0;
    double band_ulp = 0.0;
    std::vector<SoftPixelClass> classes;  ///< H*W, row 0 = top
    /// H*W: the exact count of unblocked samples (ambiguous ones counted unblocked), for the
    /// Monte-Carlo error and pictures.
    std::vector<uint16_t> exact_visible;
    [[nodiscard]] bool passed() const {
        return sample_holes == 0 && sample_acne == 0 && count_wrong == 0 && code_wrong == 0 && beam_lit_wrong == 0 &&
               beam_shadowed_wrong == 0 && facing_wrong == 0 && unfinished == 0 && first_sample_mismatches == 0 &&
               origin_wrong_side == 0 && origin_beyond_band == 0;
    }
};

/// Bands: CheckOptions::ray_ulps moves the origin along and across each segment (the walk's own
/// float error); `light_ulps` moves the sample point on the light (a driver whose / and sqrt are
/// not correctly rounded lands there within a few ulps of the regenerated point; llvmpipe lands
/// on it bit for bit, which first_sample_mismatches checks).
struct SoftCheckOptions {
    CheckOptions base;
    double light_ulps = 4.0;
    /// Points on the light's rim each beam-test answer is checked against.
    int rim_points = 32;
};

[[nodiscard]] SoftCheckReport check_soft_dump(const FrameDump& dump, const SoftCheckOptions& options = {});

/// The exact count of unblocked samples among first_sample .. first_sample + samples - 1 of the
/// sequence (light_samples.hpp) for every pixel of `dump` whose samples were due (shadow codes 0,
/// 1, 4), from the origins it traced; 0 elsewhere. The reference the Monte-Carlo error of a frame
/// is measured against (a sample grazing its pixel's plane counts as blocked, as the shader's rule).
[[nodiscard]] std::vector<uint16_t> exact_soft_visibility(const FrameDump& dump, int samples, int first_sample);

[[nodiscard]] nlohmann::json soft_check_report_json(const SoftCheckReport& r, const SoftCheckOptions& options);

}  // namespace gridshadow
