#include "render_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace gridshadow {
namespace {

// A .gsg's own two-level grid serves a twolevel frame unless another budget is asked for.
bool keeps_file_grid(const PreparedScene& p, const GridRequest& r) {
    return p.from_gsg && r.method == Method::twolevel && !r.budget && p.grid.budget() > 0;
}

}  // namespace

BuildSettings grid_settings(const GridRequest& r) {
    BuildSettings s = r.build;
    switch (r.method) {
        case Method::twolevel:
            if (r.budget) s.budget = *r.budget;
            break;
        case Method::uniform:
            s.uniform_resolution = r.uniform_resolution;
            break;
        case Method::brute:
        case Method::shadowmap:
        case Method::pcss:
            s.single_cell = true;
            break;
        case Method::bvh:
            s.bvh = true;
            break;
    }
    return s;
}

void rebuild_grid(PreparedScene& p, const GridRequest& r) {
    if (keeps_file_grid(p, r)) return;
    p.grid = rebuild_shadow_grid(p.grid, grid_settings(r));
}

PreparedScene prepare_scene(const std::filesystem::path& input, const GridRequest& request) {
    std::string ext = input.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".gsg") return PreparedScene{build_shadow_grid(input, request.file, grid_settings(request)), false};
    PreparedScene p{ShadowGrid::load(input), true};
    rebuild_grid(p, request);
    return p;
}

}  // namespace gridshadow
