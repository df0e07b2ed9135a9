// gridshadow-check: verifies a gridshadow-render --dump against the exact CGAL reference.
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli_parse.hpp"
#include "atomic_file.hpp"
#include "cli_error.hpp"
#include "error.hpp"
#include "image_io.hpp"
#include "shadow_check.hpp"
#include "soft_shadow_check.hpp"

using namespace gridshadow;

int main(int argc, char** argv) {
    CLI::App app{"Checks a --dump's shadows against the exact CGAL reference; exit 2 on holes, acne, walk errors, unfinished walks or origins outside the band."};
    std::string dir, image;
    bool json = false;
    CheckOptions opt;
    app.add_option("DUMP_DIR", dir, "Directory written by gridshadow-render --dump")->required();
    app.add_flag("--json", json, "Print the metrics as one JSON object");
    app.add_option("--image", image, "Write a PNG of the verdicts (holes red, acne blue, ambiguous yellow, unfinished green)");
    app.add_option("--band-relative", opt.relative, "Surface ambiguity band relative to |p|")->capture_default_str();
    app.add_option("--band-ulps", opt.surface_ulps,
                   "Surface ambiguity band in float ulps of the scene's largest coordinate (the widest of the bands applies)")
        ->capture_default_str();
    app.add_option("--band-scale", opt.scale_fraction, "Surface ambiguity band as a fraction of the scene's diagonal")
        ->capture_default_str();
    app.add_option("--ray-band-ulps", opt.ray_ulps,
                   "Walk check: how far the traced origin may move (ulps of the scene's largest coordinate) before a wrong answer counts")
        ->capture_default_str();
    double light_ulps = 4.0;
    app.add_option("--light-band-ulps", light_ulps,
                   "Area lights: how far a sample point on the light may move (ulps of its coordinates) before a wrong "
                   "answer counts")
        ->capture_default_str();
    int list = 0;
    app.add_option("--list", list, "Print the first N holes, acne, facing-rule errors and unfinished walks (x, y, triangle, position)");
    if (const auto status = parse_command_line(app, argc, argv)) return *status;
    return report_errors(dir, [&]() -> int {
        if (!image.empty()) check_output_path(image);  // before the work, not after it
        const FrameDump dump = read_frame_dump(dir);
        // --image: the verdicts as RGB, one pixel each.
        const auto write_verdicts = [&](const std::vector<uint8_t>& px) {
            try {
                write_png(image, px, dump.frame.width, dump.frame.height, 3);
            } catch (const std::runtime_error& e) {
                throw InputError(e.what());
            }
        };
        if (dump.light.is_area()) {
            if (dump.method == "pcss")
                throw InputError(fmt::format("{}: a pcss frame filters a shadow map and traces no segment: nothing in it "
                                             "to check exactly (its error against the exact reference: gridshadow-bench "
                                             "--methods soft)",
                                             dir));
            SoftCheckOptions soft;
            soft.base = opt;
            soft.light_ulps = light_ulps;
            const SoftCheckReport r = check_soft_dump(dump, soft);
            if (!image.empty()) {
                std::vector<uint8_t> px(r.classes.size() * 3, 0);
                for (std::size_t i = 0; i < r.classes.size(); ++i) {
                    uint8_t rgb[3] = {0, 0, 0};
                    const double v = r.samples ? double(r.exact_visible[i]) / r.samples : 0.0;
                    switch (r.classes[i]) {
                        case SoftPixelClass::none: break;
                        case SoftPixelClass::ok: rgb[0] = rgb[1] = rgb[2] = static_cast<uint8_t>(40 + 180 * v); break;
                        case SoftPixelClass::facing: rgb[0] = rgb[1] = rgb[2] = 30; break;
                        case SoftPixelClass::wrong: rgb[0] = 255; break;
                        case SoftPixelClass::facing_wrong: rgb[0] = 255; rgb[2] = 255; break;
                        case SoftPixelClass::ambiguous: rgb[0] = 255; rgb[1] = 220; break;
                        case SoftPixelClass::unfinished: rgb[1] = 255; break;
                    }
                    std::copy(rgb, rgb + 3, px.begin() + static_cast<std::ptrdiff_t>(3 * i));
                }
                write_verdicts(px);
            }
            for (std::size_t i = 0, shown = 0; i < r.classes.size() && static_cast<int>(shown) < list; ++i) {
                const SoftPixelClass c = r.classes[i];
                if (c != SoftPixelClass::wrong && c != SoftPixelClass::facing_wrong && c != SoftPixelClass::unfinished) continue;
                ++shown;
                const auto& f = dump.frame;
                std::cerr << fmt::format("{} at x {} y {}: triangle {}, code {}, {} of {} samples unblocked ({} exactly), "
                                         "beam class {}\n",
                                         c == SoftPixelClass::wrong ? "wrong" : c == SoftPixelClass::unfinished ? "unfinished"
                                                                                                             : "facing rule",
                                         i % f.width, i / f.width, f.triangle[i], int(f.shadow[i]), f.samples[4 * i],
                                         r.samples, r.exact_visible[i], f.samples[4 * i + 1]);
            }
            if (json) {
                auto j = soft_check_report_json(r, soft);
                j["dump"] = dir;
                j["method"] = dump.method;
                j["light"] = light_shape_name(dump.light);
                std::cout << j.dump(2) << "\n";
            } else {
                std::cout << fmt::format("{}: {} light, {} samples from {}: {} pixels sampled ({} beam lit, {} beam shadowed, "
                                         "{} traced); {} samples checked one by one: {} holes, {} acne, {} ambiguous; "
                                         "{} counts wrong, {} codes wrong, {} beam answers wrong, {} first samples "
                                         "not regenerated\n",
                                         dir, light_shape_name(dump.light), r.samples, r.first_sample, r.sampled_pixels,
                                         r.beam_lit, r.beam_shadowed, r.sampled, r.samples_checked, r.sample_holes,
                                         r.sample_acne, r.samples_ambiguous, r.count_wrong, r.code_wrong,
                                         r.beam_lit_wrong + r.beam_shadowed_wrong, r.first_sample_mismatches);
            }
            return r.passed() ? 0 : 2;
        }
        const CheckReport r = check_dump(dump, opt);
        if (!image.empty()) {
            std::vector<uint8_t> px(r.classes.size() * 3, 0);
            for (std::size_t i = 0; i < r.classes.size(); ++i) {
                uint8_t rgb[3] = {0, 0, 0};
                switch (r.classes[i]) {
                    case PixelClass::none: break;
                    case PixelClass::lit_ok: rgb[0] = rgb[1] = rgb[2] = 200; break;
                    case PixelClass::shadow_ok: rgb[0] = rgb[1] = rgb[2] = 90; break;
                    case PixelClass::facing_ok: rgb[0] = rgb[1] = rgb[2] = 50; break;
                    case PixelClass::hole: rgb[0] = 255; break;
                    case PixelClass::acne: rgb[2] = 255; break;
                    case PixelClass::facing_wrong: rgb[0] = 255; rgb[2] = 255; break;
                    case PixelClass::ambiguous: rgb[0] = 255; rgb[1] = 220; break;
                    case PixelClass::unfinished: rgb[1] = 255; break;
                }
                std::copy(rgb, rgb + 3, px.begin() + static_cast<std::ptrdiff_t>(3 * i));
            }
            write_verdicts(px);
        }
        for (std::size_t i = 0, shown = 0; i < r.classes.size() && static_cast<int>(shown) < list; ++i) {
            const PixelClass c = r.classes[i];
            if (c != PixelClass::hole && c != PixelClass::acne && c != PixelClass::facing_wrong &&
                c != PixelClass::unfinished)
                continue;
            ++shown;
            const auto& f = dump.frame;
            std::cerr << fmt::format("{} at x {} y {}: triangle {}, position ({:.9g}, {:.9g}, {:.9g}), ours {}\n",
                                     c == PixelClass::hole         ? "hole"
                                     : c == PixelClass::acne       ? "acne"
                                     : c == PixelClass::unfinished ? "unfinished"
                                                                   : "facing rule",
                                     i % f.width, i / f.width, f.triangle[i], f.position[3 * i], f.position[3 * i + 1],
                                     f.position[3 * i + 2], int(f.shadow[i]));
        }
        if (json) {
            auto j = check_report_json(r, opt);
            j["dump"] = dir;
            j["method"] = dump.method;
            std::cout << j.dump(2) << "\n";
        } else {
            std::cout << fmt::format("{}: {} traced, {} holes ({} clusters, largest {}), {} acne, {} facing-rule "
                                     "errors, {} ambiguous ({:.4f}% of traced); recall {:.6f}, precision {:.6f}\n",
                                     dir, r.traced, r.holes, r.hole_clusters, r.largest_hole_cluster, r.acne,
                                     r.facing_wrong, r.ambiguous, r.traced ? 100.0 * r.ambiguous / r.traced : 0.0,
                                     r.recall, r.precision);
            // Only where there are any: scripts parse the line above.
            std::cout << fmt::format("{}: walk on the traced segments: {} holes, {} acne ({} more within the ray band); "
                                     "origin: {} holes, {} acne, {} on the wrong side of its triangle, {} beyond a caster, {} beyond the "
                                     "band (farthest {:.2f} ulps)\n",
                                     dir, r.walk_holes, r.walk_acne, r.walk_ambiguous, r.origin_holes, r.origin_acne,
                                     r.origin_wrong_side, r.origin_beyond_caster, r.origin_beyond_band,
                                     r.origin_distance_max_ulps);
            if (r.unfinished > 0)
                std::cout << fmt::format("{}: {} unfinished (a loop cap cut the walk and no resume pass finished it)\n",
                                         dir, r.unfinished);
        }
        return r.passed() ? 0 : 2;
    });
}
