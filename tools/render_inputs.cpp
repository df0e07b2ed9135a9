#include "render_inputs.hpp"

#include <algorithm>
#include <cctype>

#include "grid_file.hpp"
#include "scene.hpp"

namespace gridshadow {

void rebuild_grid(PreparedScene& p, const GridRequest& r) {
    BuildReport report;
    BuildOptions opt = r.build;
    switch (r.method) {
        case Method::twolevel:
            if (p.from_gsg && !r.budget && p.gs.grid.budget) return;  // keep the file's grid
            if (r.budget) opt.budget = *r.budget;
            p.gs.grid = build_grid(p.gs.scene, opt, report);
            break;
        case Method::uniform:
            opt.uniform_resolution = r.uniform_resolution;
            p.gs.grid = build_grid(p.gs.scene, opt, report);
            break;
        case Method::brute:
        case Method::shadowmap:  // traces nothing; the triangles still give the shading normals
            p.gs.grid = single_cell_grid(p.gs.scene);
            break;
    }
    p.build_seconds = report.seconds;
}

PreparedScene prepare_scene(const std::filesystem::path& input, const GridRequest& request) {
    PreparedScene p;
    std::string ext = input.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".gsg") {
        p.gs = read_grid_file(input);
        p.from_gsg = true;
    } else {
        MeshSceneOptions mesh_options;
        mesh_options.max_memory_bytes = request.build.max_memory_bytes;
        p.gs.scene = load_scene_input(input, mesh_options).geometry;
    }
    p.casters = caster_bounds(p.gs.scene);
    rebuild_grid(p, request);
    return p;
}

}  // namespace gridshadow
