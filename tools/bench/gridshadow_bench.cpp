// gridshadow-bench: run time against error, against every alternative, measured side by side in
// one run: build time, GPU bytes, frame time (GPU timer queries, median after a warm-up), rays/s
// and exact error (gridshadow-check's reference) per scene x method x parameter; the ablation of
// each skip switch; Embree 3 on exactly the same shadow rays; preprocess scaling 1k..4M.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <thread>

#include "bench_plots.hpp"
#include "bvh_build.hpp"
#include "bench_scenes.hpp"
#include "bench_summary.hpp"
#include "cpu_mirror_anchor.hpp"
#include "embree_anchor.hpp"
#include "library_paths.hpp"
#include "empty_reach.hpp"
#include "focus_box.hpp"
#include "gl_context.hpp"
#include "grid_builder.hpp"
#include "render_inputs.hpp"
#include "row_log.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "segment_tracer.hpp"
#include "shadow_check.hpp"
#include "simd_model.hpp"
#include "soft_bench.hpp"

using namespace gridshadow;
using namespace gridshadow::bench;

namespace {

constexpr int kEmbreeRounds = 7;  // timed traces per side in the Embree comparison (median)
constexpr int kBuildRounds = 3;   // grid and BVH builds per side in the build comparison (median)
constexpr int kVersusFrames = 15; // frames per side in the twolevel-uniform head-to-head (median)

struct Config {
    int size = 1024;
    int height = 0;  ///< 0: square frames (size x size)
    int repeat = 5;
    bool check = true;
    std::optional<std::filesystem::path> shader_dir;  // shader variants for A/B experiments
    int max_texture_size = 0;  ///< > 0: the sweep's frames packed for this texture side (pages)
};

struct RunRow {
    std::string scene, method, param;
    std::size_t triangles = 0;
    double build_s = 0, frame_ms = 0, rays_per_s = 0;
    int64_t gpu_bytes = 0;
    std::size_t traced = 0, holes = 0, acne = 0, facing_wrong = 0, ambiguous = 0;
    /// The check's split: answers the walk got wrong on the segments it traced, and surface
    /// errors the origins made (shadow_check.hpp).
    std::size_t walk_errors = 0, origin_errors = 0;
    double mismatched_pct = 0;
    std::size_t unfinished = 0;  ///< pixels no resume pass finished (loop_cap.hpp)
    int resume_passes = 0;       ///< resume passes of the checked frame
    std::size_t pixels = 0;      ///< of the frame read back (width x height as rendered)
};

/// A swept grid, to be built again for the head-to-head: its row, method and parameters.
struct Candidate {
    std::size_t row = 0;
    Method method = Method::twolevel;
    int param = 0;
    BuildOptions opt;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// `opt` carries the twolevel densities; the budget or the uniform resolution is `param`. The
/// builder's own options (densities the public BuildSettings do not sweep), wrapped as the
/// ShadowGrid the public renderer draws.
ShadowGrid grid_for(const BenchScene& s, Method m, int param, double* build_s, BuildOptions opt = {}) {
    GridScene gs{s.geometry, {}, {}};
    BuildReport report;
    const auto t0 = std::chrono::steady_clock::now();
    if (m == Method::twolevel) {
        opt.budget = static_cast<uint32_t>(param);
        gs.grid = build_grid(s.geometry, opt, report);
    } else if (m == Method::uniform) {
        opt.uniform_resolution = param;
        gs.grid = build_grid(s.geometry, opt, report);
    } else {
        gs.grid = single_cell_grid(s.geometry);
    }
    *build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ShadowGrid(std::make_shared<const GridScene>(std::move(gs)), *build_s);
}

/// The BVH peer over the scene's casters (Method::bvh), built with `opt`.
ShadowGrid bvh_for(const BenchScene& s, double* build_s, const BvhBuildOptions& opt = {}) {
    GridScene gs{s.geometry, single_cell_grid(s.geometry), {}};
    gs.bvh = build_bvh(s.geometry, opt, build_s);
    return ShadowGrid(std::make_shared<const GridScene>(std::move(gs)), *build_s);
}

/// The threads every CPU side of a comparison gets: llvmpipe's (LP_NUM_THREADS where set, else
/// one per core, as llvmpipe takes them).
int bench_threads() {
    if (const char* v = std::getenv("LP_NUM_THREADS"); v && std::atoi(v) > 0) return std::atoi(v);
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

RenderSettings settings_for(const BenchScene& s, Method m, const Config& c) {
    RenderSettings rs;
    rs.width = c.size;
    rs.height = c.height > 0 ? c.height : c.size;
    rs.shader_dir = c.shader_dir;
    rs.method = m;
    // Frames are timed flat-shaded, as every earlier run was: the bench compares shadows, and
    // smooth shading's own cost is measured apart (docs/performance.md, "Smooth shading").
    rs.shading = Shading::flat;
    rs.camera = frame_camera(s.focus, static_cast<float>(rs.width) / static_cast<float>(rs.height));
    rs.light = default_light(s.focus);
    return rs;
}

RunRow measure(const BenchScene& s, const ShadowGrid& grid, RenderSettings rs, const Config& c, std::string method,
               std::string param, double build_s, FrameImages* keep = nullptr) {
    ShadowRenderer r(grid, {}, rs, c.max_texture_size);
    (void)r.render();
    std::vector<double> ms;
    for (int i = 0; i < c.repeat; ++i) ms.push_back(r.render());
    RunRow row;
    row.scene = s.name;
    row.method = std::move(method);
    row.param = std::move(param);
    row.triangles = s.geometry.triangles.size();
    row.build_s = build_s;
    row.frame_ms = median(ms);
    row.gpu_bytes = r.texture_bytes();
    FrameDump dump;
    (void)r.render(true);  // the timed frames once more, with their visible points recorded
    dump.frame = r.read_back(true);
    row.pixels = dump.frame.shadow.size();
    for (uint8_t v : dump.frame.shadow) row.traced += v <= 1 || v == 3;
    row.resume_passes = r.last_resume_passes();
    row.rays_per_s = row.traced / (row.frame_ms * 1e-3);
    if (c.check) {
        dump.scene = s.geometry;
        dump.light = rs.light;
        dump.eye = rs.camera.eye;
        const CheckReport cr = check_dump(dump);
        row.holes = cr.holes;
        row.acne = cr.acne;
        row.facing_wrong = cr.facing_wrong;
        row.ambiguous = cr.ambiguous;
        row.walk_errors = cr.walk_holes + cr.walk_acne;
        row.origin_errors = cr.origin_holes + cr.origin_acne;
        row.unfinished = cr.unfinished;
        row.mismatched_pct = 100.0 * static_cast<double>(cr.holes + cr.acne + cr.facing_wrong + cr.unfinished) /
                             std::max<std::size_t>(1, cr.traced);
    }
    if (keep) *keep = std::move(dump.frame);
    return row;
}

// The target "twolevel >= 2x the best uniform grid at <= memory", measured side by side: the
// fastest twolevel row of the sweep against the fastest uniform row that needs no more GPU memory,
// both renderers alive, frames alternating (one row of the sweep alone moves with the machine's
// load by more than the differences it compares). A third renderer in the same rotation times the
// frame without its walk (WalkRequest::trace): G-buffer, pre-pass and shading, which every
// traversal pays, so uniform / floor bounds the speed-up any traversal could give, and the tracing
// parts (frame - floor) compare the walks alone. Null where no uniform grid fits.
nlohmann::json versus_uniform(const BenchScene& s, const std::vector<RunRow>& rows, const std::vector<Candidate>& swept,
                              const Config& c, const ShadowGrid* bvh) {
    const Candidate* two = nullptr;
    const Candidate* uni = nullptr;
    for (const Candidate& k : swept)
        if (k.method == Method::twolevel && (!two || rows[k.row].frame_ms < rows[two->row].frame_ms)) two = &k;
    if (!two) return nullptr;
    for (const Candidate& k : swept)
        if (k.method == Method::uniform && rows[k.row].gpu_bytes <= rows[two->row].gpu_bytes &&
            (!uni || rows[k.row].frame_ms < rows[uni->row].frame_ms))
            uni = &k;
    if (!uni) return nullptr;
    double unused = 0;
    const ShadowGrid g_two = grid_for(s, two->method, two->param, &unused, two->opt);
    const ShadowGrid g_uni = grid_for(s, uni->method, uni->param, &unused, uni->opt);
    ShadowRenderer r_two(g_two, {}, settings_for(s, Method::twolevel, c));
    ShadowRenderer r_uni(g_uni, {}, settings_for(s, Method::uniform, c));
    RenderSettings floor_settings = settings_for(s, Method::twolevel, c);
    floor_settings.walk.trace = false;
    ShadowRenderer r_floor(g_two, {}, floor_settings);
    // The BVH peer in the same rotation, where it is measured.
    std::optional<ShadowRenderer> r_bvh;
    if (bvh) r_bvh.emplace(*bvh, GetProcAddress{}, settings_for(s, Method::bvh, c));
    (void)r_two.render();
    (void)r_uni.render();
    (void)r_floor.render();
    if (r_bvh) (void)r_bvh->render();
    std::vector<double> ms_two, ms_uni, ms_floor, ms_bvh;
    for (int i = 0; i < kVersusFrames; ++i) {
        ms_two.push_back(r_two.render());
        ms_uni.push_back(r_uni.render());
        ms_floor.push_back(r_floor.render());
        if (r_bvh) ms_bvh.push_back(r_bvh->render());
    }
    // Exact methods agree pixel for pixel; a difference would make the race meaningless.
    const auto shadow = r_two.read_back(false).shadow;
    const bool same = shadow == r_uni.read_back(false).shadow && (!r_bvh || shadow == r_bvh->read_back(false).shadow);
    const double t = median(ms_two), u = median(ms_uni), f = median(ms_floor);
    // Tracing parts within 5 % of a frame are noise (small frames): no ratio of them.
    const bool resolved = t - f > 0.05 * t && u - f > 0.05 * u;
    nlohmann::json v{{"scene", s.name}, {"twolevel", rows[two->row].param}, {"uniform", rows[uni->row].param},
            {"twolevel_ms", t}, {"uniform_ms", u}, {"ratio", u / t}, {"floor_ms", f}, {"bound", u / f},
            {"tracing_ratio", resolved ? nlohmann::json((u - f) / (t - f)) : nlohmann::json()}, {"twolevel_bytes", rows[two->row].gpu_bytes},
            {"uniform_bytes", rows[uni->row].gpu_bytes}, {"same_shadow", same}, {"frames", kVersusFrames}};
    if (r_bvh) {
        const double b = median(ms_bvh);
        v["bvh_ms"] = b;
        v["bvh_ratio"] = b / t;
        v["bvh_tracing_ratio"] = t - f > 0.05 * t && b - f > 0.05 * b ? nlohmann::json((b - f) / (t - f)) : nlohmann::json();
        v["bvh_bytes"] = r_bvh->texture_bytes();
    }
    return v;
}

// The shadow rays of a frame, exactly as the shader traced them (read back with the positions),
// in 4x4 tiles of the screen (tiles row by row, each row by row): neighbours stay neighbours in
// the GPU segment pass's groups and in Embree's packets.
std::vector<ShadowRay> frame_rays(const FrameImages& f, const RenderSettings& rs) {
    std::vector<std::size_t> order;
    const auto w = static_cast<std::size_t>(f.width), h = static_cast<std::size_t>(f.height);
    for (std::size_t ty = 0; ty < h; ty += 4)
        for (std::size_t tx = 0; tx < w; tx += 4)
            for (std::size_t y = ty; y < std::min(ty + 4, h); ++y)
                for (std::size_t x = tx; x < std::min(tx + 4, w); ++x) order.push_back(y * w + x);
    std::vector<ShadowRay> rays;
    for (const std::size_t i : order) {
        if (f.shadow[i] > 1) continue;
        ShadowRay r;
        r.origin = glm::vec3(f.ray[4 * i], f.ray[4 * i + 1], f.ray[4 * i + 2]);
        r.t_max = f.ray[4 * i + 3];
        r.dir = rs.light.directional ? rs.light.value : rs.light.value - r.origin;
        r.exclude = f.triangle[i];
        rays.push_back(r);
    }
    return rays;
}

void write_csv(const std::string& path, const std::vector<RunRow>& rows) {
    std::ofstream out(path);
    out << "scene,method,param,triangles,build_s,gpu_bytes,frame_ms,rays_per_s,traced,holes,acne,facing_wrong,ambiguous,"
           "mismatched_pct,unfinished,resume_passes\n";
    for (const RunRow& r : rows)
        out << fmt::format("{},{},{},{},{:.6f},{},{:.3f},{:.0f},{},{},{},{},{},{:.5f},{},{}\n", r.scene, r.method, r.param,
                           r.triangles, r.build_s, r.gpu_bytes, r.frame_ms, r.rays_per_s, r.traced, r.holes, r.acne,
                           r.facing_wrong, r.ambiguous, r.mismatched_pct, r.unfinished, r.resume_passes);
}

nlohmann::json row_json(const RunRow& r) {
    return {{"scene", r.scene}, {"method", r.method}, {"param", r.param}, {"triangles", r.triangles},
            {"build_s", r.build_s}, {"gpu_bytes", r.gpu_bytes}, {"frame_ms", r.frame_ms}, {"rays_per_s", r.rays_per_s},
            {"traced", r.traced}, {"holes", r.holes}, {"acne", r.acne}, {"facing_wrong", r.facing_wrong},
            {"ambiguous", r.ambiguous}, {"mismatched_pct", r.mismatched_pct}, {"unfinished", r.unfinished},
            {"resume_passes", r.resume_passes}, {"pixels", r.pixels}, {"walk_errors", r.walk_errors},
            {"origin_errors", r.origin_errors}};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Benchmarks gridshadow against every alternative, side by side in one run."};
    bool quick = false, no_embree = false;
    std::string out_dir = "bench-results";
    std::vector<std::string> scenes_arg;
    Config c;
    app.add_flag("--quick", quick, "Seconds-long smoke run (small frames, few parameters)");
    app.add_option("--out", out_dir, "Directory for CSV, JSON and plots")->capture_default_str();
    app.add_option("--scenes", scenes_arg, "Comma-separated scenes (default: all of the mode)")
        ->delimiter(',')
        ->check(CLI::IsMember({"teapot", "five_cubes", "teapot_100k", "teapot_1m", "stadium", "city_block", "room"}));
    app.add_option("--size", c.size, "Frame width and height")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--height", c.height, "Frame height, when it differs from --size's width (3840x2160: --size 3840 --height 2160)")
        ->check(CLI::PositiveNumber);
    app.add_option("--repeat", c.repeat, "Timed frames per run (median)")->capture_default_str();
    app.add_flag("--no-embree", no_embree, "Skip the Embree anchor");
    app.add_option("--max-texture-size", c.max_texture_size,
                   "Pack the sweep's frames for textures of at most N texels a side (many pages; exactness at the limit)")
        ->check(CLI::Range(64, 1 << 20));
    bool no_check = false;
    app.add_flag("--no-check", no_check, "Timing only: skip the error check against the exact reference (shader experiments)");
    std::vector<std::string> methods;
    app.add_option("--methods", methods, "Comma-separated subset (default: all)")
        ->delimiter(',')
        ->check(CLI::IsMember({"twolevel", "density", "uniform", "bvh", "brute", "shadowmap", "ablation", "embree", "scaling", "library",
                               "soft"}));
    SoftBenchConfig soft;
    app.add_option("--soft-error-size", soft.error_size, "soft: side of the frames the error against the exact reference is measured on")
        ->capture_default_str()
        ->check(CLI::Range(16, 4096));
    app.add_option("--soft-reference-samples", soft.reference_samples, "soft: samples per pixel of the exact reference")
        ->capture_default_str()
        ->check(CLI::Range(16, 65535));
    std::string shader_dir;
    app.add_option("--shader-dir", shader_dir, "Read the shaders from DIR instead of the embedded copies (A/B experiments)")
        ->check(CLI::ExistingDirectory);
    std::string backend = "osmesa";
    app.add_option("--backend", backend, "osmesa or egl (a GPU through EGL: tools/device/)")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->capture_default_str();
    std::string source_dir = GRIDSHADOW_SOURCE_DIR;
    app.add_option("--source-dir", source_dir,
                   "Checkout the scenes come from: DIR/meshes/ (a GPU machine's kit)")
        ->check(CLI::ExistingDirectory)
        ->capture_default_str();
    std::string rows_path;
    app.add_option("--rows", rows_path, "Also write every row as one JSON line as it finishes (default: OUT/rows.jsonl)");
    double scene_seconds = 0.0;
    app.add_option("--scene-seconds", scene_seconds,
                   "Trim a scene's sweeps once they have run this long (0: never); the budget-32 row and the Embree "
                   "comparison are always measured, the trimmed rows are counted in rows.jsonl")
        ->check(CLI::NonNegativeNumber);
    std::string summarize;
    app.add_option("--summarize", summarize, "Only write DIR/summary.md and the plots from DIR/results.json (and the run's CSV files)");
    CLI11_PARSE(app, argc, argv);
    try {
        if (!summarize.empty() && std::filesystem::exists(summarize + "/soft.json") &&
            !std::filesystem::exists(summarize + "/results.json")) {  // a soft-shadow run: its plot
            std::ifstream in(summarize + "/soft.json");
            const std::string png = write_soft_plot(summarize, nlohmann::json::parse(in).at("rows"));
            if (!png.empty()) std::cout << png << "\n";
            return 0;
        }
        if (!summarize.empty()) {
            std::ifstream in(summarize + "/results.json");
            if (!in) throw std::runtime_error(summarize + "/results.json: cannot open");
            const nlohmann::json results = nlohmann::json::parse(in);
            std::ofstream(summarize + "/summary.md") << summarize_results(results);
            std::cout << summarize << "/summary.md\n";
            for (const std::string& png : write_plots(summarize, results)) std::cout << png << "\n";
            return 0;
        }
        const std::string& src = source_dir;
        if (!shader_dir.empty()) c.shader_dir = shader_dir;
        c.check = !no_check;
        if (quick) {
            c.size = std::min(c.size, 128);
            if (c.height > 0) c.height = std::min(c.height, 128);
            c.repeat = std::min(c.repeat, 2);
        }
        std::vector<std::string> scenes = quick ? std::vector<std::string>{"teapot", "stadium"}
                                                : std::vector<std::string>{"teapot", "five_cubes", "teapot_100k", "teapot_1m", "stadium", "city_block", "room"};
        if (!scenes_arg.empty()) scenes = scenes_arg;
        const std::vector<int> budgets = quick ? std::vector<int>{8, 32} : std::vector<int>{4, 8, 16, 32, 64, 128};
        const std::vector<int> uniform = quick ? std::vector<int>{16, 64} : std::vector<int>{8, 16, 32, 64, 128, 256};
        const std::vector<int> maps = quick ? std::vector<int>{1024} : std::vector<int>{512, 1024, 2048, 4096, 8192};
        const std::vector<float> biases = quick ? std::vector<float>{0.002f} : std::vector<float>{0.0005f, 0.002f, 0.008f};
        const auto wanted = [&](const std::string& what) {
            return methods.empty() || std::find(methods.begin(), methods.end(), what) != methods.end();
        };
        // Coarse/fine densities around the defaults, at budget 32: each varied with the other kept.
        const BuildOptions defaults;
        std::vector<std::pair<double, double>> densities;
        for (double cd : quick ? std::vector<double>{1.0 / 16.0} : std::vector<double>{1.0 / 256.0, 1.0 / 16.0, 1.0 / 4.0})
            if (cd != defaults.coarse_density) densities.emplace_back(cd, defaults.fine_density);
        for (double fd : quick ? std::vector<double>{} : std::vector<double>{0.25, 4.0}) densities.emplace_back(defaults.coarse_density, fd);
        std::filesystem::create_directories(out_dir);
        ContextOptions context_options;
        context_options.backend = parse_backend(backend);
        auto ctx = create_context(context_options);
        std::vector<RunRow> rows, ablation;
        nlohmann::json embree_rows = nlohmann::json::array(), versus_rows = nlohmann::json::array(),
                       library_rows = nlohmann::json::array();
        RowLog row_log(rows_path.empty() ? out_dir + "/rows.jsonl" : rows_path);
        row_log.write("machine", {{"renderer", ctx->description()}, {"vendor", ctx->vendor()}, {"backend", backend}, {"size", c.size},
                                  {"height", c.height > 0 ? c.height : c.size}, {"checked", c.check}});
        // Each row kept and logged as it finishes.
        auto keep = [&](std::vector<RunRow>& into, RunRow row, const char* kind) {
            row_log.write(kind, row_json(row));
            into.push_back(std::move(row));
        };
        // Soft shadows: only where named (an exact 4,096-sample reference per scene takes minutes).
        if (std::find(methods.begin(), methods.end(), "soft") != methods.end()) {
            soft.size = c.size;
            soft.repeat = c.repeat;
            soft.check = c.check;
            if (quick) {
                soft.error_size = std::min(soft.error_size, 48);
                soft.reference_samples = std::min(soft.reference_samples, 256);
                soft.samples = {1, 16};
            }
            nlohmann::json soft_rows = nlohmann::json::array();
            for (const std::string& name : scenes_arg.empty() ? std::vector<std::string>{"teapot", "stadium", "five_cubes"} : scenes_arg)
                for (const auto& row : soft_bench_scene(make_bench_scene(name, src), soft)) {
                    row_log.write("soft", row);
                    soft_rows.push_back(row);
                }
            std::ofstream(out_dir + "/soft.json") << nlohmann::json{{"renderer", ctx->description()}, {"size", soft.size},
                                                                   {"error_size", soft.error_size},
                                                                   {"reference_samples", soft.reference_samples},
                                                                   {"rows", soft_rows}}
                                                           .dump(2)
                                                  << "\n";
            std::cout << out_dir << "/soft.json\n";
            if (const std::string png = write_soft_plot(out_dir, soft_rows); !png.empty()) std::cout << png << "\n";
            if (std::all_of(methods.begin(), methods.end(), [](const std::string& m) { return m == "soft"; })) return 0;
        }
        for (const std::string& name : scenes) {
            const BenchScene s = make_bench_scene(name, src);
            std::cerr << fmt::format("{}: {} triangles\n", name, s.geometry.triangles.size());
            // --scene-seconds: once the scene has run that long, its optional rows are skipped.
            const auto scene_start = std::chrono::steady_clock::now();
            std::size_t trimmed = 0;
            auto trim = [&] {
                const double ran = std::chrono::duration<double>(std::chrono::steady_clock::now() - scene_start).count();
                const bool over = scene_seconds > 0.0 && ran > scene_seconds;
                trimmed += over;
                return over;
            };
            // Reported however the scene's iteration ends.
            struct AtEnd {
                std::function<void()> f;
                ~AtEnd() { f(); }
            } report_trimmed{[&] {
                if (trimmed == 0) return;
                std::cerr << fmt::format("{}: {} rows trimmed after {} s (--scene-seconds)\n", name, trimmed, scene_seconds);
                row_log.write("trimmed", {{"scene", name}, {"rows", trimmed}, {"scene_seconds", scene_seconds}});
            }};
            FrameImages reference_frame;
            std::vector<Candidate> swept;  // twolevel and uniform rows, for the head-to-head
            double build_s = 0;
            const bool need_reference = wanted("embree") && !no_embree;
            for (int b : budgets) {
                if (!wanted("twolevel") && !(b == 32 && need_reference)) continue;
                if (b != 32 && trim()) continue;
                const ShadowGrid gs = grid_for(s, Method::twolevel, b, &build_s);
                keep(rows, measure(s, gs, settings_for(s, Method::twolevel, c), c, "twolevel", std::to_string(b), build_s,
                                   b == 32 ? &reference_frame : nullptr),
                     "run");
                if (wanted("twolevel")) swept.push_back({rows.size() - 1, Method::twolevel, b, {}});
            }
            for (const auto& [cd, fd] : densities) {
                if (!wanted("density")) break;
                if (trim()) continue;
                BuildOptions opt;
                opt.coarse_density = cd;
                opt.fine_density = fd;
                const ShadowGrid gs = grid_for(s, Method::twolevel, 32, &build_s, opt);
                // "32 c=1/64 f=1": budget, coarse cells per triangle (as 1/k), fine cells per triangle.
                const std::string param = fmt::format("32 c=1/{:g} f={:g}", 1.0 / cd, fd);
                keep(rows, measure(s, gs, settings_for(s, Method::twolevel, c), c, "twolevel", param, build_s), "run");
                swept.push_back({rows.size() - 1, Method::twolevel, 32, opt});
            }
            for (int u : uniform) {
                if (!wanted("uniform")) break;
                if (trim()) continue;
                const ShadowGrid gs = grid_for(s, Method::uniform, u, &build_s);
                keep(rows, measure(s, gs, settings_for(s, Method::uniform, c), c, "uniform", std::to_string(u), build_s), "run");
                swept.push_back({rows.size() - 1, Method::uniform, u, {}});
            }
            // The BVH peer: Embree's SAH build with spatial splits and leaves of 4 (the product's
            // Method::bvh), and the builds tried beside it.
            std::optional<ShadowGrid> bvh_grid;
            double bvh_build_s = 0;
            struct BvhTried {
                const char* param;
                BvhBuildOptions opt;
            };
            const std::vector<BvhTried> bvh_tried =
                quick ? std::vector<BvhTried>{{"sah+splits leaf 4", {}}}
                      : std::vector<BvhTried>{{"sah+splits leaf 4", {}},
                                              {"sah+splits leaf 1", {.max_leaf = 1}},
                                              {"sah+splits leaf 2", {.max_leaf = 2}},
                                              {"sah+splits leaf 8", {.max_leaf = 8}},
                                              {"sah leaf 4", {.spatial_splits = false}},
                                              {"4-wide sah+splits leaf 4", {.width = 4}}};
            for (const BvhTried& t : bvh_tried) {
                if (!wanted("bvh") && !(need_reference && &t == &bvh_tried.front())) break;
                if (&t != &bvh_tried.front() && trim()) continue;
                double b = 0;
                const ShadowGrid g = bvh_for(s, &b, t.opt);
                keep(rows, measure(s, g, settings_for(s, Method::bvh, c), c, "bvh", t.param, b), "run");
                if (&t == &bvh_tried.front()) {
                    bvh_grid = g;
                    bvh_build_s = b;
                }
            }
            if (nlohmann::json v = versus_uniform(s, rows, swept, c, bvh_grid ? &*bvh_grid : nullptr); !v.is_null()) {
                std::cerr << v.dump() << "\n";
                row_log.write("versus_uniform", v);
                versus_rows.push_back(std::move(v));
            }
            if (wanted("library") && !trim()) {
                // The library's paths (the include, the mask pass) beside the tools' frame, budget 32.
                nlohmann::json l = library_paths(grid_for(s, Method::twolevel, 32, &build_s),
                                                 settings_for(s, Method::twolevel, c), kVersusFrames,
                                                 [&](const char* name) { return ctx->proc_address(name); });
                l["scene"] = s.name;
                std::cerr << l.dump() << "\n";
                row_log.write("library", l);
                library_rows.push_back(std::move(l));
            }
            if (wanted("brute") && s.geometry.triangles.size() <= 10000 && !trim()) {  // brute force only where it finishes
                const ShadowGrid gs = grid_for(s, Method::brute, 0, &build_s);
                Config bc = c;
                bc.repeat = 1;
                keep(rows, measure(s, gs, settings_for(s, Method::brute, c), bc, "brute", "", build_s), "run");
            }
            for (int m : maps)
                for (float bias : biases) {
                    if (!wanted("shadowmap")) break;
                    if (trim()) continue;
                    const ShadowGrid gs = grid_for(s, Method::shadowmap, 0, &build_s);
                    RenderSettings rs = settings_for(s, Method::shadowmap, c);
                    rs.shadowmap_size = m;
                    rs.shadowmap_bias = bias;
                    keep(rows, measure(s, gs, rs, c, "shadowmap", fmt::format("{}/{}", m, bias), 0.0), "run");
                }
            if (!wanted("ablation") && !need_reference) continue;
            // Ablation: each skip switched off in turn, twolevel at budget 32.
            double build32_s = 0;
            const ShadowGrid grid32 = grid_for(s, Method::twolevel, 32, &build32_s);
            const GridScene& gs32 = grid32.data();
            // The last two rows put the rule of empty_reach_where_it_pays to the test: jumps off
            // where the grid has them, on where it has not.
            std::optional<ShadowGrid> forced_jumps;
            // The last row costs the resume passes where the grid may meet the driver's loop cap
            // (loop_cap.hpp): without them the frame is not exact there, only maybe faster.
            for (int k = 0; k < 10 && wanted("ablation"); ++k) {
                if (trim()) continue;
                RenderSettings rs = settings_for(s, Method::twolevel, c);
                const char* what[] = {"all skips on", "no clip", "no empty-cell skip", "no facing-away skip",
                                      "no specialized variant", "no pre-pass", "no empty-space jumps",
                                      "empty-space jumps forced", "no resume passes (loop cap ignored)",
                                      "no focus pre-pass"};
                if (k == 1) rs.walk.clip_to_grid = false;
                if (k == 2) rs.walk.skip_empty_cells = false;
                if (k == 3) rs.skip_facing_away = false;
                if (k == 4) rs.walk.specialize = false;
                if (k == 5) rs.prepass = Prepass::never;
                if (k == 6) rs.walk.jump_empty_space = false;
                if (k == 8) rs.walk.resume = false;
                if (k == 9) rs.walk.focus = false;
                if (k == 7) {
                    GridScene jumping = gs32;
                    jumping.grid.empty_reach = compute_empty_reach(jumping.grid);
                    forced_jumps.emplace(std::make_shared<const GridScene>(std::move(jumping)));
                }
                Config ac = c;
                ac.check = false;
                keep(ablation, measure(s, k == 7 ? *forced_jumps : grid32, rs, ac, "twolevel", what[k], build32_s), "ablation");
            }
            forced_jumps.reset();
            if (need_reference) {
                const RenderSettings rs = settings_for(s, Method::twolevel, c);
                const auto rays = frame_rays(reference_frame, rs);
                // Builds interleaved too (ours, Embree's, ...), median of kBuildRounds each: one
                // build of either side alone moved by 2x between runs.
                std::vector<double> our_builds{build32_s}, embree_builds, bvh_builds{bvh_build_s};
                std::optional<EmbreeAnchor> embree_built;
                const int threads = bench_threads();
                for (int i = 0; i < kBuildRounds; ++i) {
                    if (i > 0) {
                        double b = 0;
                        (void)grid_for(s, Method::twolevel, 32, &b);
                        our_builds.push_back(b);
                        (void)bvh_for(s, &b);
                        bvh_builds.push_back(b);
                    }
                    embree_built.emplace(s.geometry, threads);
                    embree_builds.push_back(embree_built->build_seconds());
                }
                EmbreeAnchor& embree = *embree_built;
                SegmentTracer gpu(gs32, query_texture_limits(), {.shader_dir = c.shader_dir});
                // Where the pre-pass runs, the same tracer without it is the ablation of the figure.
                std::optional<SegmentTracer> one_pass;
                if (gpu.uses_prepass())
                    one_pass.emplace(gs32, query_texture_limits(), SegmentTracerOptions{.shader_dir = c.shader_dir, .prepass = Prepass::never});
                // The same passes with the walk compiled out: reading the segments, the pre-pass,
                // writing the answers. rays / its time bounds the rate any walk could reach here.
                SegmentTracer floor(gs32, query_texture_limits(), {.shader_dir = c.shader_dir, .walk = false});
                // The peers on the same rays: the BVH walked in GLSL, and the fastest uniform grid of
                // the sweep that needs no more GPU memory than the two-level grid (where it ran).
                SegmentTracer bvh_gpu(bvh_grid->data(), query_texture_limits(), {.shader_dir = c.shader_dir});
                // The 4-wide layout tried beside it, in the same rotation.
                double unused_s = 0;
                const ShadowGrid wide_grid = bvh_for(s, &unused_s, {.width = 4});
                SegmentTracer wide_gpu(wide_grid.data(), query_texture_limits(), {.shader_dir = c.shader_dir});
                std::optional<ShadowGrid> uni_grid;
                std::string uni_param;
                {
                    int64_t two_bytes = -1;
                    for (const RunRow& r : rows)
                        if (r.scene == name && r.method == "twolevel" && r.param == "32") two_bytes = r.gpu_bytes;
                    const Candidate* best = nullptr;
                    for (const Candidate& k : swept)
                        if (k.method == Method::uniform && rows[k.row].gpu_bytes <= two_bytes &&
                            (!best || rows[k.row].frame_ms < rows[best->row].frame_ms))
                            best = &k;
                    double unused = 0;
                    if (best) {
                        uni_grid = grid_for(s, Method::uniform, best->param, &unused);
                        uni_param = rows[best->row].param;
                    }
                }
                std::optional<SegmentTracer> uni_gpu;
                if (uni_grid) uni_gpu.emplace(uni_grid->data(), query_texture_limits(), SegmentTracerOptions{.shader_dir = c.shader_dir});
                constexpr int kPacketWidths[] = {8, 16};
                // Interleaved after one warm-up trace each, so all see the same machine load;
                // the same statistic (median) on every side.
                std::vector<double> ours_ms, one_pass_ms, embree_ms, floor_ms, mirror_ms, bvh_ms, uni_ms, wide_ms;
                std::vector<std::vector<double>> packet_ms(std::size(kPacketWidths));
                std::vector<uint8_t> ours, theirs, ours_one_pass, mirror, bvh_answers, uni_answers, wide_answers;
                std::vector<std::vector<uint8_t>> packet_answers(std::size(kPacketWidths));
                for (int i = 0; i <= kEmbreeRounds; ++i) {
                    ours = gpu.trace(rays);
                    if (one_pass) ours_one_pass = one_pass->trace(rays);
                    theirs = embree.trace(rays);
                    if (i > 0) embree_ms.push_back(embree.last_seconds() * 1e3);
                    for (std::size_t w = 0; w < std::size(kPacketWidths); ++w) {
                        packet_answers[w] = embree.trace_packets(rays, kPacketWidths[w]);
                        if (i > 0) packet_ms[w].push_back(embree.last_seconds() * 1e3);
                    }
                    bvh_answers = bvh_gpu.trace(rays);
                    wide_answers = wide_gpu.trace(rays);
                    if (uni_gpu) uni_answers = uni_gpu->trace(rays);
                    (void)floor.trace(rays);
                    double mirror_s = 0;
                    mirror = trace_with_cpu_mirror(gs32, rays, mirror_s);
                    if (i == 0) continue;
                    mirror_ms.push_back(mirror_s * 1e3);
                    floor_ms.push_back(floor.last_ms());
                    ours_ms.push_back(gpu.last_ms());
                    bvh_ms.push_back(bvh_gpu.last_ms());
                    wide_ms.push_back(wide_gpu.last_ms());
                    if (uni_gpu) uni_ms.push_back(uni_gpu->last_ms());
                    if (one_pass) one_pass_ms.push_back(one_pass->last_ms());
                }
                std::size_t differ = 0, mirror_differ = 0, peers_differ = 0;
                for (std::size_t i = 0; i < rays.size(); ++i) {
                    differ += ours[i] != theirs[i] || (one_pass && ours_one_pass[i] != theirs[i]);
                    mirror_differ += mirror[i] != theirs[i];
                    bool other = bvh_answers[i] != theirs[i] || wide_answers[i] != theirs[i] || (uni_gpu && uni_answers[i] != theirs[i]);
                    for (const auto& a : packet_answers) other = other || a[i] != theirs[i];
                    peers_differ += other;
                }
                // The BVH's walk counted as the grid's is: inner nodes and triangle tests per ray.
                SegmentTracer bvh_counting(bvh_grid->data(), query_texture_limits(), {.shader_dir = c.shader_dir, .counters = true});
                (void)bvh_counting.trace(rays);
                double bvh_nodes = 0, bvh_tests = 0, bvh_group_nodes = 0, bvh_group_tests = 0;
                for (const glm::uvec2& k : bvh_counting.last_counters()) {
                    bvh_nodes += k.x;
                    bvh_tests += k.y;
                }
                for (const glm::uvec2& k : bvh_counting.last_group_counters()) {
                    bvh_group_nodes += k.x;
                    bvh_group_tests += k.y;
                }
                std::size_t best_width = 0;
                for (std::size_t w = 1; w < std::size(kPacketWidths); ++w)
                    if (median(packet_ms[w]) < median(packet_ms[best_width])) best_width = w;
                nlohmann::json packets = nlohmann::json::object();
                for (std::size_t w = 0; w < std::size(kPacketWidths); ++w)
                    packets[std::to_string(kPacketWidths[w])] = rays.size() / (median(packet_ms[w]) * 1e-3);
                const auto frame_of = [&](const char* method, const std::string& param) {
                    for (const RunRow& r : rows)
                        if (r.scene == name && r.method == method && r.param == param) return nlohmann::json(r.frame_ms);
                    return nlohmann::json();
                };
                const auto bytes_of = [&](const char* method, const std::string& param) {
                    for (const RunRow& r : rows)
                        if (r.scene == name && r.method == method && r.param == param) return nlohmann::json(r.gpu_bytes);
                    return nlohmann::json();
                };
                // The work behind the figure: one more trace with the shader's counters compiled in.
                SegmentTracer counting(gs32, query_texture_limits(), {.shader_dir = c.shader_dir, .counters = true});
                (void)counting.trace(rays);
                double cells = 0, tests = 0;
                for (const glm::uvec2& k : counting.last_counters()) {
                    cells += k.x;
                    tests += k.y;
                }
                // What llvmpipe runs: each lane as long as the longest walk of its SIMD group.
                double group_cells = 0, group_tests = 0;
                for (const glm::uvec2& k : counting.last_group_counters()) {
                    group_cells += k.x;
                    group_tests += k.y;
                }
                // Where the lockstep groups spend their loop passes (simd_model.hpp), where the grid has
                // sub-grids (the walk's nesting the model follows).
                nlohmann::json simd = nullptr;
                if (!gs32.grid.subgrids.empty()) {
                    const std::optional<FocusBox> focus = find_focus_box(gs32);
                    const SimdModel sm = model_simd_groups(gs32, rays, SegmentTracer::kSimdGroup,
                                                           wants_skip_empty_coarse(gs32.grid), focus ? &*focus : nullptr);
                    const auto passes = [](const LoopPasses& p) {
                        return nlohmann::json{{"coarse", p.coarse}, {"skip", p.skip}, {"lists", p.lists}, {"tests", p.tests}, {"fine", p.fine}};
                    };
                    simd = {{"groups", sm.groups}, {"lockstep", passes(sm.lockstep)}, {"costliest_alone", passes(sm.costliest_alone)},
                            {"coarse_cells_per_ray", sm.coarse_cells_per_ray}, {"fine_cells_per_ray", sm.fine_cells_per_ray}};
                }
                // The same for the BVH peer's loops (binary layout).
                const BvhSimdModel bm = model_bvh_simd_groups(bvh_grid->data(), rays, SegmentTracer::kSimdGroup);
                const nlohmann::json bvh_simd = {
                    {"groups", bm.groups},
                    {"lockstep", {{"nodes", bm.lockstep.nodes}, {"tests", bm.lockstep.tests}}},
                    {"costliest_alone", {{"nodes", bm.costliest_alone.nodes}, {"tests", bm.costliest_alone.tests}}}};
                const double our_build = median(our_builds), embree_build = median(embree_builds);
                const double ours_rps = rays.size() / (median(ours_ms) * 1e-3), embree_rps = rays.size() / (median(embree_ms) * 1e-3);
                embree_rows.push_back({{"scene", name}, {"rays", rays.size()}, {"gridshadow_rays_per_s", ours_rps},
                                       {"embree_rays_per_s", embree_rps}, {"ratio", ours_rps / embree_rps},
                                       {"answers_differ", differ}, {"cells_per_ray", cells / rays.size()},
                                       {"tests_per_ray", tests / rays.size()},
                                       {"group_cells_per_ray", group_cells / rays.size()},
                                       {"group_tests_per_ray", group_tests / rays.size()}, {"gridshadow_build_s", our_build},
                                       {"embree_build_s", embree_build}, {"build_ratio", our_build / embree_build},
                                       {"prepass", gpu.uses_prepass()},
                                       {"one_pass_rays_per_s", one_pass ? rays.size() / (median(one_pass_ms) * 1e-3) : ours_rps},
                                       {"floor_rays_per_s", rays.size() / (median(floor_ms) * 1e-3)},
                                       {"bound", rays.size() / (median(floor_ms) * 1e-3) / embree_rps},
                                       {"cpu_mirror_rays_per_s", rays.size() / (median(mirror_ms) * 1e-3)},
                                       {"cpu_mirror_ratio", rays.size() / (median(mirror_ms) * 1e-3) / embree_rps},
                                       {"cpu_mirror_answers_differ", mirror_differ}, {"simd_model", simd},
                                       {"embree_threads", embree.threads()},
                                       {"embree_packet_rays_per_s", rays.size() / (median(packet_ms[best_width]) * 1e-3)},
                                       {"embree_packet_width", kPacketWidths[best_width]}, {"embree_packets", packets},
                                       {"bvh_rays_per_s", rays.size() / (median(bvh_ms) * 1e-3)},
                                       {"bvh_wide_rays_per_s", rays.size() / (median(wide_ms) * 1e-3)},
                                       {"bvh_simd_model", bvh_simd},
                                       {"bvh_nodes_per_ray", bvh_nodes / rays.size()}, {"bvh_tests_per_ray", bvh_tests / rays.size()},
                                       {"bvh_group_nodes_per_ray", bvh_group_nodes / rays.size()},
                                       {"bvh_group_tests_per_ray", bvh_group_tests / rays.size()},
                                       {"bvh_build_s", median(bvh_builds)},
                                       {"uniform", uni_gpu ? nlohmann::json(uni_param) : nlohmann::json()},
                                       {"uniform_rays_per_s", uni_gpu ? nlohmann::json(rays.size() / (median(uni_ms) * 1e-3)) : nlohmann::json()},
                                       {"peers_answers_differ", peers_differ},
                                       {"frame_ms", {{"twolevel", frame_of("twolevel", "32")}, {"bvh", frame_of("bvh", "sah+splits leaf 4")},
                                                     {"uniform", uni_gpu ? frame_of("uniform", uni_param) : nlohmann::json()}}},
                                       {"gpu_bytes", {{"twolevel", bytes_of("twolevel", "32")}, {"bvh", bytes_of("bvh", "sah+splits leaf 4")},
                                                      {"uniform", uni_gpu ? bytes_of("uniform", uni_param) : nlohmann::json()}}}});
                std::cerr << embree_rows.back().dump() << "\n";
                row_log.write("embree", embree_rows.back());
            }
        }
        // Preprocess scaling: 1k .. 4M triangles.
        nlohmann::json scaling = nlohmann::json::array();
        std::vector<int> levels = quick ? std::vector<int>{4, 8, 16} : std::vector<int>{4, 8, 16, 32, 64, 125, 250};
        if (!wanted("scaling")) levels.clear();
        std::vector<std::pair<double, double>> scaling_xy;
        for (int level : levels) {
            const SceneGeometry g = teapot_casters(src, level);
            std::vector<double> t;
            for (int i = 0; i < (quick ? 1 : 3); ++i) {
                BuildReport report;
                BuildOptions opt;
                (void)build_grid(g, opt, report);
                t.push_back(report.seconds);
            }
            const double sec = median(t);
            scaling_xy.emplace_back(static_cast<double>(g.triangles.size()), sec);
            scaling.push_back({{"triangles", g.triangles.size()}, {"build_s", sec}});
            row_log.write("scaling", scaling.back());
            std::cerr << fmt::format("preprocess {} triangles: {:.4f} s\n", g.triangles.size(), sec);
        }
        const double slope = loglog_fit(scaling_xy).slope;

        write_csv(out_dir + "/results.csv", rows);
        write_csv(out_dir + "/ablation.csv", ablation);
        {
            std::ofstream sc(out_dir + "/scaling.csv");
            sc << "triangles,build_s\n";
            for (const auto& p : scaling) sc << p["triangles"].get<std::size_t>() << "," << p["build_s"].get<double>() << "\n";
        }
        nlohmann::json all;
        all["machine"] = {{"renderer", ctx->description()}, {"backend", backend}, {"lp_num_threads", std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : ""}};
        all["size"] = c.size;
        all["height"] = c.height > 0 ? c.height : c.size;
        all["repeat"] = c.repeat;
        all["checked"] = c.check;  // false: --no-check, the error columns were not measured
        all["runs"] = nlohmann::json::array();
        for (const RunRow& r : rows) all["runs"].push_back(row_json(r));
        all["ablation"] = nlohmann::json::array();
        for (const RunRow& r : ablation) all["ablation"].push_back(row_json(r));
        all["embree"] = embree_rows;
        all["versus_uniform"] = versus_rows;
        all["library"] = library_rows;
        all["preprocess_scaling"] = {{"points", scaling}, {"loglog_slope", slope}};
        std::ofstream(out_dir + "/results.json") << all.dump(2) << "\n";
        std::ofstream(out_dir + "/summary.md") << summarize_results(all);
        std::cout << fmt::format("wrote {}/results.csv, ablation.csv, scaling.csv, results.json, summary.md; preprocess log-log slope {:.3f}\n",
                                 out_dir, slope);
        if (const auto pngs = write_plots(out_dir, all); !pngs.empty()) {
            std::cout << "plots:";
            for (const std::string& png : pngs) std::cout << " " << png;
            std::cout << "\n";
        }
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
