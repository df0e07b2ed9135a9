#include "soft_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "grid_builder.hpp"
#include <gridshadow/shadow_grid.hpp>
#include <gridshadow/shadow_renderer.hpp>
#include "soft_shadow_check.hpp"

namespace gridshadow::bench {
namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

ShadowGrid grid_of(const BenchScene& s, bool single_cell) {
    GridScene gs{s.geometry, {}, {}};
    BuildReport report;
    BuildOptions opt;
    opt.budget = 32;
    gs.grid = single_cell ? single_cell_grid(s.geometry) : build_grid(s.geometry, opt, report);
    return ShadowGrid(std::make_shared<const GridScene>(std::move(gs)), 0.0);
}

RenderSettings settings(const BenchScene& s, Method m, int size, const Light& light, int samples) {
    RenderSettings rs;
    rs.width = rs.height = size;
    rs.method = m;
    rs.shading = Shading::flat;  // as the bench's other frames
    rs.camera = frame_camera(s.focus, 1.0f);
    rs.light = light;
    rs.samples = samples;
    return rs;
}

FrameDump dump_of(const ShadowRenderer& r, const BenchScene& s, const RenderSettings& rs) {
    FrameDump d;
    d.frame = r.read_back(true);
    d.scene = s.geometry;
    d.light = rs.light;
    d.eye = rs.camera.eye;
    d.samples = rs.samples;
    d.first_sample = rs.first_sample;
    return d;
}

bool due(const FrameImages& f, std::size_t i) {
    const uint8_t c = f.shadow[i];
    return f.triangle[i] >= 0 && (c == 0 || c == 1 || c == 4);
}

}  // namespace

Light bench_sphere_light(const BenchScene& s) {
    return Light{false, default_light(s.focus).value, LightShape::sphere, 0.05f * s.focus.diagonal()};
}

nlohmann::json soft_bench_scene(const BenchScene& s, const SoftBenchConfig& c) {
    const Light sphere = bench_sphere_light(s);
    const Light hard{false, sphere.value};
    const ShadowGrid grid = grid_of(s, false), single = grid_of(s, true);
    // The exact reference, once: 4,096 samples per pixel from the traced frame's own origins.
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<uint16_t> reference;
    {
        const RenderSettings rs = settings(s, Method::twolevel, c.error_size, sphere, 1);
        ShadowRenderer r(grid, {}, rs);
        (void)r.render(true);
        reference = exact_soft_visibility(dump_of(r, s, rs), c.reference_samples, 0);
    }
    const double reference_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << fmt::format("{}: exact reference of {} samples at {}x{} in {:.1f} s\n", s.name, c.reference_samples,
                             c.error_size, c.error_size, reference_s);
    nlohmann::json rows = nlohmann::json::array();
    ShadowRenderer r_hard(grid, {}, settings(s, Method::twolevel, c.size, hard, 1));
    for (int n : c.samples) {
        const RenderSettings rs_two = settings(s, Method::twolevel, c.size, sphere, n);
        const RenderSettings rs_pcss = settings(s, Method::pcss, c.size, sphere, n);
        ShadowRenderer r_two(grid, {}, rs_two), r_pcss(single, {}, rs_pcss);
        (void)r_hard.render();
        (void)r_two.render();
        (void)r_pcss.render();
        std::vector<double> ms_hard, ms_two, ms_pcss;
        for (int k = 0; k < c.repeat; ++k) {
            ms_hard.push_back(r_hard.render());
            ms_two.push_back(r_two.render());
            ms_pcss.push_back(r_pcss.render());
        }
        const double hard_ms = median(ms_hard);
        // The timed traced frame's beam classes and, checked sample by sample, its exactness.
        (void)r_two.render(true);
        const FrameDump timed = dump_of(r_two, s, rs_two);
        std::size_t lit = 0, shadowed = 0, sampled = 0, facing = 0, due_pixels = 0;
        for (std::size_t i = 0; i < timed.frame.shadow.size(); ++i) {
            if (!due(timed.frame, i)) {
                facing += timed.frame.shadow[i] == 2;
                continue;
            }
            ++due_pixels;
            const uint32_t b = timed.frame.samples[4 * i + 1];
            lit += b == 1;
            shadowed += b == 2;
            sampled += b == 3;
        }
        nlohmann::json check = nullptr;
        if (c.check) {
            const SoftCheckReport cr = check_soft_dump(timed);
            check = {{"samples_checked", cr.samples_checked}, {"sample_holes", cr.sample_holes}, {"sample_acne", cr.sample_acne},
                     {"samples_ambiguous", cr.samples_ambiguous}, {"count_wrong", cr.count_wrong},
                     {"beam_wrong", cr.beam_lit_wrong + cr.beam_shadowed_wrong},
                     {"first_sample_mismatches", cr.first_sample_mismatches}, {"unfinished", cr.unfinished},
                     {"passed", cr.passed()}, {"seconds", cr.seconds}};
        }
        // The error: both methods' visibility at the error size against the reference.
        for (Method m : {Method::twolevel, Method::pcss}) {
            const RenderSettings rs = settings(s, m, c.error_size, sphere, n);
            ShadowRenderer r(m == Method::pcss ? single : grid, {}, rs);
            (void)r.render(true);
            const FrameImages f = r.read_back(false);
            double sum = 0.0, sum_pen = 0.0, worst = 0.0;
            std::size_t count = 0, count_pen = 0;
            for (std::size_t i = 0; i < f.shadow.size(); ++i) {
                if (f.triangle[i] < 0 || (!due(f, i) && f.shadow[i] != 2)) continue;
                const double truth = reference[i] / static_cast<double>(c.reference_samples);
                const double ours = due(f, i) ? f.samples[4 * i] / static_cast<double>(n) : 0.0;
                const double e = (ours - truth) * (ours - truth);
                sum += e;
                ++count;
                worst = std::max(worst, std::abs(ours - truth));
                if (reference[i] > 0 && reference[i] < c.reference_samples) {
                    sum_pen += e;
                    ++count_pen;
                }
            }
            const bool traced = m == Method::twolevel;
            const double ms = median(traced ? ms_two : ms_pcss);
            nlohmann::json row{{"scene", s.name}, {"method", traced ? "twolevel" : "pcss"}, {"samples", n}, {"size", c.size},
                               {"frame_ms", ms}, {"hard_ms", hard_ms}, {"ratio", ms / hard_ms},
                               {"rmse", count ? std::sqrt(sum / count) : 0.0},
                               {"rmse_penumbra", count_pen ? std::sqrt(sum_pen / count_pen) : 0.0},
                               {"worst", worst}, {"error_pixels", count}, {"penumbra_pixels", count_pen},
                               {"error_size", c.error_size}, {"reference_samples", c.reference_samples}};
            if (traced) {
                const double d = std::max<double>(1.0, static_cast<double>(due_pixels));
                row["beam_lit_share"] = lit / d;
                row["beam_shadowed_share"] = shadowed / d;
                row["sampled_share"] = sampled / d;
                row["due_pixels"] = due_pixels;
                row["check"] = check;
            }
            std::cerr << fmt::format("{} {} N={}: {:.1f} ms ({:.2f}x hard {:.1f}), rmse {:.4f}, penumbra {:.4f}, worst {:.3f}\n",
                                     s.name, row["method"].get<std::string>(), n, ms, ms / hard_ms, hard_ms,
                                     row["rmse"].get<double>(), row["rmse_penumbra"].get<double>(), worst);
            rows.push_back(row);
        }
    }
    return rows;
}

std::string write_soft_plot(const std::string& dir, const nlohmann::json& rows) {
    std::ofstream csv(dir + "/soft.csv");
    csv << "scene,method,samples,frame_ms,hard_ms,ratio,rmse,rmse_penumbra,worst,beam_lit_share,beam_shadowed_share,sampled_share\n";
    std::vector<std::string> scenes;
    // Grouped by method, so each method's points of a scene are consecutive: one line each.
    std::vector<nlohmann::json> sorted(rows.begin(), rows.end());
    std::stable_sort(sorted.begin(), sorted.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
        return a.at("method").get<std::string>() > b.at("method").get<std::string>();
    });
    for (const auto& r : sorted) {
        const std::string scene = r.at("scene").get<std::string>();
        if (std::find(scenes.begin(), scenes.end(), scene) == scenes.end()) scenes.push_back(scene);
        csv << fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f},{:.4f}\n", scene,
                           r.at("method").get<std::string>(), r.at("samples").get<int>(), r.at("frame_ms").get<double>(),
                           r.at("hard_ms").get<double>(), r.at("ratio").get<double>(), r.at("rmse").get<double>(),
                           r.at("rmse_penumbra").get<double>(), r.at("worst").get<double>(), r.value("beam_lit_share", 0.0),
                           r.value("beam_shadowed_share", 0.0), r.value("sampled_share", 0.0));
    }
    csv.close();
    std::string gp =
        "set datafile separator ','\nset grid\nset terminal pngcairo size 1200,420 noenhanced\nset output 'soft.png'\n"
        "set logscale xy\nset xlabel 'frame ms'\nset ylabel 'RMSE of visibility'\n"
        "set key top right\n";
    gp += fmt::format("set multiplot layout 1,{}\n", scenes.size());
    for (const std::string& scene : scenes)
        gp += fmt::format(
            "set title '{0}'\nplot 'soft.csv' using ((strcol(1) eq '{0}' && strcol(2) eq 'twolevel') ? $4 : 1/0):7 "
            "with linespoints title 'twolevel', '' using ((strcol(1) eq '{0}' && strcol(2) eq 'pcss') ? $4 : 1/0):7 with "
            "linespoints title 'pcss', '' using ((strcol(1) eq '{0}') ? $4 : 1/0):7:(sprintf('%d', $3)) with labels offset 1,1 "
            "notitle\n",
            scene);
    gp += "unset multiplot\n";
    std::ofstream(dir + "/soft.gp") << gp;
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0 || std::system(("cd '" + dir + "' && gnuplot soft.gp").c_str()) != 0)
        return {};
    return dir + "/soft.png";
}

}  // namespace gridshadow::bench
