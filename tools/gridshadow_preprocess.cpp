// gridshadow-preprocess: mesh or scene -> budgeted two-level grid (.gsg) with statistics.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <mutex>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "atomic_file.hpp"
#include "build_stats.hpp"
#include "cli_error.hpp"
#include "cli_parse.hpp"
#include "error.hpp"
#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "import_options.hpp"
#include "scene.hpp"

using namespace gridshadow;

namespace {

// Shows progress on stderr once a load or a build has taken more than a second.
class Progress {
public:
    explicit Progress(const char* what) : what_(what) {}
    void operator()(double fraction) {
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard lock(mutex_);
        if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(250)) return;
        last_ = now;
        shown_ = true;
        if (tty_) std::fprintf(stderr, "\r%s: %3.0f%%", what_, 100.0 * fraction);
        else std::fprintf(stderr, "%s: %3.0f%%\n", what_, 100.0 * fraction);
    }
    void finish() {
        if (shown_ && tty_) std::fprintf(stderr, "\r%s: done\n", what_);
    }

private:
    const char* what_;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
    bool shown_ = false;
    bool tty_ = ::isatty(2) != 0;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Builds the budgeted two-level shadow grid of a mesh or scene file."};
    std::string input, output;
    ImportFlags import_flags;
    BuildOptions opt;
    opt.empty_reach = false;  // the file does not carry it; whoever reads the file computes it
    bool json = false;
    app.add_option("INPUT", input, "Mesh (.obj .off .ply .stl), scene (.gltf .glb .fbx .dae .3ds ...) or scene file (.json)")->required();
    app.add_option("-o,--output", output, "Output .gsg file")->required();
    app.add_option("--budget", opt.budget, "Most triangles per voxel")->capture_default_str();
    app.add_option("--uniform", opt.uniform_resolution,
                   "Single-level uniform grid with N cells per axis (no sub-grids)");
    add_import_options(app, import_flags);
    app.add_option("--coarse-density", opt.coarse_density, "Coarse cells per triangle")->capture_default_str();
    app.add_option("--fine-density", opt.fine_density, "Initial fine cells per triangle of a split cell")
        ->capture_default_str();
    app.add_option("--max-fine-res", opt.max_fine_resolution, "Sub-grid resolution cap per axis")
        ->capture_default_str();
    app.add_option("--max-fine-cells-per-tri", opt.max_fine_cells_per_triangle,
                   "Sub-grid memory cap: fine cells per triangle of the split cell")
        ->capture_default_str();
    app.add_option("--min-fine-cell-margins", opt.min_fine_cell_margins,
                   "Smallest fine cell per axis, in margins (delta): cells far smaller than the margin shorten no list")
        ->capture_default_str();
    app.add_flag("--json", json, "Print the statistics as one JSON object on stdout");
    uint64_t max_memory_mib = 0;
    add_max_memory_option(app, max_memory_mib, "Memory limit in MiB for loading and building");
    if (const auto status = parse_command_line(app, argc, argv)) return *status;
    return report_errors(input, [&]() -> int {
        if (opt.budget < 1) throw InputError(fmt::format("--budget: {} is not at least 1", opt.budget));
        if (opt.uniform_resolution < 0 || opt.uniform_resolution > 1024)
            throw InputError(fmt::format("--uniform: {} is outside 1..1024", opt.uniform_resolution));
        if (opt.max_fine_resolution < 1 || opt.max_fine_resolution > kMaxSubgridRes)
            throw InputError(fmt::format("--max-fine-res: {} is outside 1..{}", opt.max_fine_resolution,
                                         kMaxSubgridRes));
        if (!(opt.min_fine_cell_margins >= 0.0) || !std::isfinite(opt.min_fine_cell_margins))
            throw InputError(fmt::format("--min-fine-cell-margins: {} is not a finite number, 0 or more",
                                         opt.min_fine_cell_margins));
        if (!(opt.coarse_density > 0.0) || !(opt.fine_density > 0.0))
            throw InputError("--coarse-density and --fine-density must be positive");
        const uint64_t max_memory = max_memory_bytes(max_memory_mib);
        opt.max_memory_bytes = max_memory;
        check_output_path(output);  // before the work, not after it
        const auto load_start = std::chrono::steady_clock::now();
        Progress loading("loading");
        const LoadedScene scene = load_scene_input(
            input, {parse_up_axis(import_flags.up), !import_flags.no_ground, max_memory, [&](double f) { loading(f); }});
        loading.finish();
        const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
        Progress progress("building grid");
        opt.progress = [&](double f) { progress(f); };
        BuildReport report;
        const GridScene gs{scene.geometry, build_grid(scene.geometry, opt, report)};
        progress.finish();
        const std::size_t file_bytes = write_grid_file(output, gs);
        if (json) {
            auto j = build_stats_json(scene, gs.grid, report, file_bytes);
            j["load_seconds"] = load_seconds;
            j["input"] = input;
            j["output"] = output;
            std::cout << j.dump(2) << "\n";
        } else {
            std::cout << fmt::format("{} -> {}\n", input, output)
                      << build_stats_text(scene, gs.grid, report, file_bytes);
        }
        return 0;
    });
}
