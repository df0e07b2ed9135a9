// gridshadow-render: traces the shadows of a .gsg, mesh or scene offscreen and writes a PNG.
// A client of the public API (<gridshadow/...>): it parses options, prepares the grid, renders
// with ShadowRenderer and writes what was asked (image, heatmap, dump, statistics).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <gridshadow/gridshadow.hpp>

#include "atomic_file.hpp"  // the tools' output files: checked before the work, written whole
#include "cli_error.hpp"
#include "cli_parse.hpp"
#include "cost_heatmap.hpp"
#include "frame_dump.hpp"
#include "import_options.hpp"
#include "image_io.hpp"
#include "light_options.hpp"
#include "memory_limit.hpp"
#include "render_inputs.hpp"

using namespace gridshadow;

namespace {

// One line naming the shader file and line of the first error: "DIR/traverse.glsl:20:57:
// illegal use of reserved word `this' (shade: fragment shader failed to compile; 1 more line of
// log)". With --shader-dir the file is named by its path in DIR.
std::string shader_error_line(const ShaderBuildError& e, const std::string& shader_dir) {
    std::vector<std::string> lines;
    std::istringstream log(e.log());
    for (std::string line; std::getline(log, line);)
        if (!one_line(line).empty()) lines.push_back(one_line(line));
    if (lines.empty()) return e.heading() + " (no log)";
    std::string first = lines.front();
    for (const std::string& line : lines)
        if (line.find("error") != std::string::npos) {
            first = line;
            break;
        }
    if (const auto colon = first.find(':'); !shader_dir.empty() && colon != std::string::npos) {
        const std::filesystem::path file = std::filesystem::path(shader_dir) / first.substr(0, colon);
        std::error_code ec;
        if (std::filesystem::is_regular_file(file, ec)) first = file.string() + first.substr(colon);
    }
    // "file:line:col: error: reason" -> "file:line:col: reason"
    if (const auto at = first.find(": error: "); at != std::string::npos) first.erase(at, 7);
    const std::size_t more = lines.size() - 1;
    return fmt::format("{} ({}{})", first, e.heading(),
                       more == 0 ? std::string() : fmt::format("; {} more line{} of log", more, more > 1 ? "s" : ""));
}

// The --dump directory must be creatable (or a writable directory) before anything is rendered
// or written: the dump is several files, each written atomically, so a refusal must come first.
void check_dump_dir(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::path existing = dir;
    while (!existing.empty() && !std::filesystem::exists(existing, ec))
        existing = existing.has_parent_path() ? existing.parent_path() : std::filesystem::path();
    if (existing.empty()) existing = ".";
    if (!std::filesystem::is_directory(existing, ec))
        throw InputError(fmt::format("{}: {} is not a directory", dir.string(), existing.string()));
    if (::access(existing.c_str(), W_OK | X_OK) != 0)
        throw InputError(fmt::format("{}: cannot {} {}: {}", dir.string(),
                                     existing == dir ? "write into" : "create it in", existing.string(),
                                     std::strerror(errno)));
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Renders ray-traced shadows of a .gsg, mesh or scene file offscreen."};
    std::string input, output, size = "1024x1024", eye, target, method = "twolevel",
                backend = "osmesa", dump;
    std::optional<uint32_t> budget;
    int uniform_res = 32, max_texture_size = 0, repeat = 1;
    RenderSettings rs;
    bool json = false, no_clip = false, no_skip_empty = false, no_jump = false, no_skip_facing = false, no_specialize = false, no_prepass = false,
         no_resume = false, no_trace = false, no_focus = false;
    app.add_option("INPUT", input, ".gsg, mesh (.obj .off .ply .stl), scene (.gltf .glb .fbx .dae .3ds ...) or scene file (.json)")->required();
    ImportFlags import_flags;
    add_import_options(app, import_flags);
    app.add_option("-o,--output", output, "Output PNG")->required();
    app.add_option("--size", size, "WxH")->capture_default_str();
    LightFlags light_flags;
    add_light_options(app, light_flags);
    app.add_option("--samples", rs.samples, "Area light: samples per pixel, 1..1024")->capture_default_str();
    app.add_option("--first-sample", rs.first_sample, "Area light: the first sample of each pixel's sequence");
    bool no_beam_test = false;
    app.add_flag("--no-beam-test", no_beam_test, "Area light ablation: sample every pixel (no beam test before sampling)");
    app.add_option("--eye", eye, "Camera position x,y,z (default: frames the scene)");
    app.add_option("--target", target, "Camera target x,y,z");
    app.add_option("--method", method, "twolevel, uniform, brute, shadowmap, bvh or pcss (an area light's shadow-map peer)")
        ->capture_default_str();
    app.add_option("--budget", budget, "twolevel: triangle budget per voxel (rebuilds a .gsg's grid)");
    app.add_option("--uniform-res", uniform_res, "uniform: cells per axis")->capture_default_str();
    app.add_option("--shadowmap-size", rs.shadowmap_size, "shadowmap: resolution")->capture_default_str();
    app.add_option("--shadowmap-bias", rs.shadowmap_bias, "shadowmap: depth bias")->capture_default_str();
    app.add_option("--max-texture-size", max_texture_size,
                   "Lower the texture limits the packer believes to N texels a side (N^2 per buffer)");
    app.add_option("--backend", backend, "osmesa or egl")->capture_default_str();
    std::string shading = "smooth";
    app.add_option("--shading", shading, "flat or smooth (the colour only: shadows are traced from the geometric triangles)")
        ->capture_default_str()
        ->check(CLI::IsMember({"flat", "smooth"}));
    app.add_option("--crease", rs.crease_degrees, "smooth: edges sharper than this many degrees stay sharp")
        ->capture_default_str()
        ->check(CLI::Range(0.0f, 180.0f));
    bool no_terminator_fix = false;
    app.add_flag("--no-terminator-fix", no_terminator_fix, "smooth: do not soften the shading along the shadow terminator");
    app.add_option("--repeat", repeat, "Frames timed after one warm-up frame (median reported)")->capture_default_str();
    app.add_flag("--json", json, "Print one JSON object with the frame's statistics");
    app.add_option("--dump", dump, "Write the frame as .npy arrays and meta.json into DIR");
    app.add_flag("--no-clip", no_clip, "Ablation: do not stop rays at the grid box");
    app.add_flag("--no-skip-empty", no_skip_empty, "Ablation: fetch reference ranges of empty cells");
    app.add_flag("--no-jump", no_jump, "Ablation: step through empty space cell by cell");
    app.add_flag("--no-resume", no_resume,
                 "Ablation: ignore the driver's loop cap (no resume passes: walks it cuts come back as holes)");
    app.add_flag("--no-skip-facing-away", no_skip_facing, "Ablation: trace pixels facing away from the light");
    app.add_flag("--no-specialize", no_specialize, "Ablation: always use the general two-level shader");
    app.add_flag("--no-prepass", no_prepass,
                 "Ablation: trace in one pass (no pre-pass answering the pixels that need no walk)");
    app.add_flag("--no-focus-prepass", no_focus,
                 "Ablation: the pre-pass does not answer rays that miss the focus box (by testing the few big casters)");
    app.add_flag("--no-trace", no_trace,
                 "Timing only: trace no shadow ray (every traced pixel lit), to time the rest of the frame");
    app.add_flag("--cost", rs.walk.counters, "Count cells visited and triangles tested per pixel");
    std::string heatmap, cost_channel = "triangles";
    float cost_max = 0.0f;
    bool cost_linear = false, cost_group = false;
    CLI::Option* heatmap_option =
        app.add_option("--heatmap", heatmap, "Also write the traversal-cost heatmap as PNG (implies --cost)");
    app.add_option("--cost-channel", cost_channel, "--heatmap: cells (visited) or triangles (tested)")
        ->capture_default_str()
        ->check(CLI::IsMember({"cells", "triangles"}))
        ->needs(heatmap_option);
    app.add_option("--cost-max", cost_max, "--heatmap: count at the top of the ramp (default 64 cells, 256 triangles)")
        ->needs(heatmap_option);
    app.add_flag("--cost-linear", cost_linear, "--heatmap: linear ramp (default: logarithmic)")->needs(heatmap_option);
    app.add_flag("--cost-simd-group", cost_group,
                 "--heatmap: each pixel shows the most of its SIMD group of 4x2 pixels (llvmpipe's)")
        ->needs(heatmap_option);
    uint64_t max_memory_mib = 0;
    add_max_memory_option(app, max_memory_mib, "Memory limit in MiB for loading and building a mesh or scene");
    std::string shader_dir;
    app.add_option("--shader-dir", shader_dir, "Read the shaders from DIR instead of the embedded copies");
    if (const auto status = parse_command_line(app, argc, argv)) return *status;
    return report_errors(input, [&]() -> int {
        if (std::sscanf(size.c_str(), "%dx%d", &rs.width, &rs.height) != 2 || rs.width < 1 ||
            rs.height < 1 || rs.width > 16384 || rs.height > 16384)
            throw InputError(fmt::format("--size: '{}' is not WxH within 1..16384", size));
        if (repeat < 1 || repeat > 10000) throw InputError("--repeat: must be 1..10000");
        if (rs.shadowmap_size < 16 || rs.shadowmap_size > 16384)
            throw InputError(fmt::format("--shadowmap-size: {} is outside 16..16384", rs.shadowmap_size));
        if (!std::isfinite(rs.shadowmap_bias))
            throw InputError("--shadowmap-bias: must be a finite number");
        if (max_texture_size != 0 && max_texture_size < 64)
            throw InputError(fmt::format("--max-texture-size: {} is below the minimum of 64", max_texture_size));
        const std::optional<Light> given_light = light_from_flags(light_flags);
        if (rs.samples < 1 || rs.samples > 1024) throw InputError(fmt::format("--samples: {} is outside 1..1024", rs.samples));
        if (rs.first_sample < 0) throw InputError(fmt::format("--first-sample: {} is negative", rs.first_sample));
        rs.beam_test = !no_beam_test;
        if (given_light && given_light->is_area() && method == "shadowmap")
            throw InputError("--method shadowmap: a shadow map is a point light's; an area light's peer is --method pcss");
        if ((!given_light || !given_light->is_area()) && method == "pcss")
            throw InputError("--method pcss: soft shadows of an area light (--light-sphere, --light-rect or --sun with --sun-angle)");
        if (!heatmap.empty()) rs.walk.counters = true;
        if (cost_max != 0.0f && !(cost_max >= 1.0f && std::isfinite(cost_max)))
            throw InputError(fmt::format("--cost-max: {} is not a count of at least 1", cost_max));
        if (no_trace && !heatmap.empty())
            throw InputError("--no-trace and --heatmap: a frame without shadow rays has no traversal cost");
        if (no_trace && !dump.empty())
            throw InputError("--no-trace and --dump: a frame without shadow rays is for timing, there is nothing to check");
        GridRequest req;
        try {
            req.method = parse_method(method);
        } catch (const std::invalid_argument& e) {
            throw InputError(fmt::format("--method: {}", e.what()));
        }
        if (budget && *budget < 1) throw InputError(fmt::format("--budget: {} is not at least 1", *budget));
        if (uniform_res < 1 || uniform_res > 1024)
            throw InputError(fmt::format("--uniform-res: {} is outside 1..1024", uniform_res));
        req.budget = budget;
        req.file = file_settings(import_flags);
        req.build.max_memory_bytes = max_memory_bytes(max_memory_mib);
        req.uniform_resolution = uniform_res;
        rs.method = req.method;
        if (!heatmap.empty() && uses_shadow_map(req.method))
            throw InputError("--heatmap and --method shadowmap or pcss: a shadow map traces no rays, there is no traversal cost to show");
        rs.walk.clip_to_grid = !no_clip;
        rs.walk.skip_empty_cells = !no_skip_empty;
        rs.walk.jump_empty_space = !no_jump;
        rs.walk.resume = !no_resume;
        rs.skip_facing_away = !no_skip_facing;
        rs.shading = shading == "flat" ? Shading::flat : Shading::smooth;
        rs.terminator_fix = !no_terminator_fix;
        rs.walk.specialize = !no_specialize;
        if (no_prepass) rs.prepass = Prepass::never;
        rs.walk.focus = !no_focus;
        rs.walk.trace = !no_trace;
        if (!shader_dir.empty()) rs.shader_dir = shader_dir;
        Backend be;
        try {
            be = parse_backend(backend);
        } catch (const std::invalid_argument& e) {
            throw InputError(fmt::format("--backend: {}", e.what()));
        }
        if (be == Backend::glfw) throw InputError("--backend: glfw opens a window; use gridshadow-view");

        check_output_path(output);  // before the work, not after it
        if (!heatmap.empty()) {
            check_output_path(heatmap);
            std::error_code ec_heat, ec_out;
            const auto heat_path = std::filesystem::weakly_canonical(heatmap, ec_heat);
            if (!ec_heat && heat_path == std::filesystem::weakly_canonical(output, ec_out) && !ec_out)
                throw InputError(fmt::format("--heatmap: {} is the --output file too", heatmap));
        }
        if (!dump.empty()) check_dump_dir(dump);
        // The frame's attachments (G-buffer, depth, shading, cost) and what is read back of them.
        // With counters, the group figures and the heatmap: 12 more (cost_heatmap.hpp).
        const uint64_t kFrameBytesPerPixel = rs.walk.counters ? 60 : 48;
        try {
            check_memory_limit(fmt::format("--size {}x{}", rs.width, rs.height),
                               uint64_t(rs.width) * uint64_t(rs.height) * kFrameBytesPerPixel,
                               req.build.max_memory_bytes);
        } catch (const MemoryLimitError& e) {
            throw InputError(e.what());  // about the option, not the input
        }
        const PreparedScene prepared = prepare_scene(input, req);
        const ShadowGrid& grid = prepared.grid;
        const Bounds casters = grid.caster_bounds();
        const float aspect = static_cast<float>(rs.width) / static_cast<float>(rs.height);
        rs.camera = frame_camera(casters, aspect);
        if (!target.empty()) rs.camera.target = parse_vec3(target, "--target");
        if (!eye.empty()) rs.camera.eye = parse_vec3(eye, "--eye");
        if (rs.camera.eye == rs.camera.target)
            throw InputError("--eye and --target: the camera needs two different points");
        rs.light = given_light ? *given_light : default_light(casters);

        ContextOptions co;
        co.backend = be;
        co.width = 16;
        co.height = 16;
        std::unique_ptr<GlContext> ctx;
        try {
            ctx = create_context(co);
        } catch (const std::runtime_error& e) {
            throw InputError(fmt::format("{}: {}", backend, e.what()));
        }
        if (cost_group && !has_simd_groups_of_4x2(ctx->description()))
            throw InputError(fmt::format("--cost-simd-group: the 4x2 groups are llvmpipe's with 256-bit vectors, not {}'s",
                                         ctx->description()));
        std::unique_ptr<ShadowRenderer> renderer_owner;
        try {
            // The context's own entry points (create_context loaded them).
            renderer_owner = std::make_unique<ShadowRenderer>(grid, GetProcAddress{}, rs, max_texture_size);
        } catch (const TextureLimitError& e) {
            throw InputError(fmt::format(
                "{}: too large for this GL context's textures (refused before upload): {}", input,
                e.what()));
        } catch (const ShaderBuildError& e) {
            throw InputError(shader_error_line(e, shader_dir));
        }
        ShadowRenderer& renderer = *renderer_owner;
        (void)renderer.render();  // warm-up: shader compilation and first-use costs
        std::vector<double> ms;
        for (int i = 0; i < repeat; ++i) ms.push_back(renderer.render());
        std::vector<double> sorted = ms;
        std::sort(sorted.begin(), sorted.end());
        const double median = sorted[sorted.size() / 2];
        // The dumped frame is one more of the same: same shaders, same view, its visible points
        // recorded (the timed frames skip that store).
        if (!dump.empty()) (void)renderer.render(true);
        const FrameImages frame = renderer.read_back(!dump.empty());
        std::size_t lit = 0, shadowed = 0, facing = 0, unfinished = 0, penumbra = 0;
        for (uint8_t s : frame.shadow) {
            lit += s == 0;
            shadowed += s == 1;
            facing += s == 2;
            unfinished += s == 3;
            penumbra += s == 4;
        }
        std::size_t beam[4] = {0, 0, 0, 0};
        for (std::size_t i = 0; i < frame.samples.size(); i += 4) beam[std::min<uint32_t>(frame.samples[i + 1], 3)] += 1;
        if (unfinished > 0)
            std::cerr << fmt::format("warning: {}: {} pixels unfinished: the driver's loop cap cut their walks and {} "
                                     "resume passes did not finish them (their shadow is unknown)\n",
                                     input, unfinished, renderer.last_resume_passes());
        // The group figures are llvmpipe's (cost_heatmap.hpp); another driver groups otherwise.
        const bool simd_groups = rs.walk.counters && (json || cost_group) && has_simd_groups_of_4x2(ctx->description());
        const std::vector<uint32_t> group_cost = simd_groups ? simd_group_cost(frame) : std::vector<uint32_t>{};
        // The dump, the heatmap, then the image: whichever fails, the ones before it are removed,
        // so a refused run leaves no output behind.
        WrittenDump written_dump;
        if (!dump.empty())
            written_dump = write_frame_dump(dump, frame, grid, rs, renderer.max_texture_size());
        if (!heatmap.empty()) {
            CostScale scale;
            scale.channel = cost_channel == "cells" ? CostChannel::cells : CostChannel::triangles;
            scale.max = cost_max > 0.0f ? cost_max : default_cost_max(scale.channel);
            scale.log = !cost_linear;
            try {
                write_png(heatmap, cost_heatmap(frame, cost_group ? group_cost : frame.cost, scale), frame.width, frame.height, 4);
            } catch (const std::runtime_error& e) {
                remove_dump(written_dump);
                throw InputError(e.what());
            }
        }
        try {
            write_png(output, frame.rgba, frame.width, frame.height, 4);
        } catch (const std::runtime_error& e) {
            std::error_code ec;
            if (!heatmap.empty()) std::filesystem::remove(heatmap, ec);
            remove_dump(written_dump);
            throw InputError(e.what());
        }
        if (json) {
            nlohmann::json j;
            j["method"] = method;
            j["width"] = rs.width;
            j["height"] = rs.height;
            j["frame_ms"] = median;
            j["frame_ms_samples"] = ms;
            j["shadowed_pixels"] = shadowed;
            j["lit_pixels"] = lit;
            j["facing_away_pixels"] = facing;
            j["unfinished_pixels"] = unfinished;
            j["light"] = light_shape_name(rs.light);
            if (rs.light.is_area()) {
                j["samples"] = rs.samples;
                j["first_sample"] = rs.first_sample;
                j["penumbra_pixels"] = penumbra;
                j["beam_test"] = rs.beam_test;
                j["beam_lit"] = beam[static_cast<int>(BeamClass::lit)];
                j["beam_shadowed"] = beam[static_cast<int>(BeamClass::shadowed)];
                j["sampled"] = beam[static_cast<int>(BeamClass::sampled)];
            }
            j["shadow_rays_traced"] = rs.walk.trace;
            j["resume_passes"] = renderer.last_resume_passes();
            j["max_resume_passes"] = renderer.max_resume_passes();
            j["texture_pages"] = renderer.texture_pages();
            j["texture_bytes"] = renderer.texture_bytes();
            j["prepass"] = renderer.uses_prepass();
            // Big casters the pre-pass tests for rays that miss the focus box (0: none).
            j["focus_big_casters"] = renderer.focus_big_casters();
            j["backend"] = backend;
            j["renderer"] = ctx->description();
            j["vendor"] = ctx->vendor();
            const char* threads = std::getenv("LP_NUM_THREADS");
            j["lp_num_threads"] = threads ? threads : "";
            j["triangles"] = grid.triangle_count();
            const glm::ivec3 coarse = grid.coarse_resolution();
            j["coarse_resolution"] = {coarse.x, coarse.y, coarse.z};
            j["subgrids"] = grid.subgrid_count();
            j["build_seconds"] = grid.build_seconds();
            if (const auto& counts = grid.scene_counts()) {  // a scene format's hierarchy
                j["meshes"] = counts->meshes;
                j["nodes"] = counts->nodes;
                j["instances_expanded"] = counts->instances_expanded;
                j["primitives_skipped"] = counts->primitives_skipped;
            }
            j["output"] = output;
            if (rs.walk.counters) {
                double cells = 0, tris = 0, group_cells = 0, group_tris = 0;
                std::size_t traced = 0;
                for (std::size_t i = 0; i < frame.shadow.size(); ++i) {
                    if (frame.shadow[i] > 1) continue;
                    ++traced;
                    cells += frame.cost[2 * i];
                    tris += frame.cost[2 * i + 1];
                    if (!simd_groups) continue;
                    group_cells += group_cost[2 * i];
                    group_tris += group_cost[2 * i + 1];
                }
                j["cells_visited_per_traced_pixel"] = traced ? cells / traced : 0.0;
                j["triangles_tested_per_traced_pixel"] = traced ? tris / traced : 0.0;
                // Each pixel charged its SIMD group's most: a lower bound on llvmpipe's work.
                if (simd_groups) {
                    j["group_cells_visited_per_traced_pixel"] = traced ? group_cells / traced : 0.0;
                    j["group_triangles_tested_per_traced_pixel"] = traced ? group_tris / traced : 0.0;
                }
                if (!heatmap.empty()) j["heatmap"] = heatmap;
            }
            std::cout << j.dump(2) << "\n";
        } else {
            std::cout << fmt::format("{}: {}x{} {} on {}: {:.2f} ms/frame, {} lit, {} shadowed, {}{} facing away{}\n",
                                     output, rs.width, rs.height, method, ctx->description(), median, lit, shadowed,
                                     rs.light.is_area() ? fmt::format("{} penumbra ({} samples), ", penumbra, rs.samples) : "",
                                     facing, rs.walk.trace ? "" : " (--no-trace: no shadow ray traced)");
        }
        return 0;
    });
}
