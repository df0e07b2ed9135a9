#include "build_stats.hpp"

#include <fmt/format.h>

namespace gridshadow {
namespace {

nlohmann::json vec_json(glm::vec3 v) { return {v.x, v.y, v.z}; }
nlohmann::json ivec_json(glm::ivec3 v) { return {v.x, v.y, v.z}; }

std::size_t casters_of(const LoadedScene& s) {
    std::size_t n = 0;
    for (uint8_t c : s.geometry.caster) n += c;
    return n;
}

}  // namespace

nlohmann::json build_stats_json(const LoadedScene& scene, const TwoLevelGrid& grid,
                                const BuildReport& report, std::size_t file_bytes) {
    const GridStats st = compute_grid_stats(grid, grid.budget);
    nlohmann::json j;
    j["triangles_in"] = scene.triangles_in;
    j["triangles_degenerate_removed"] = scene.degenerate_removed;
    j["triangles"] = scene.triangles_in - scene.degenerate_removed;
    j["ground_triangles"] = scene.ground_triangles;
    if (scene.imported) {  // where the triangles came from a scene format's hierarchy
        j["meshes"] = scene.counts.meshes;
        j["nodes"] = scene.counts.nodes;
        j["instances_expanded"] = scene.counts.instances_expanded;
        j["primitives_skipped"] = scene.counts.primitives_skipped;
    }
    j["casters"] = casters_of(scene);
    j["budget"] = grid.budget;
    j["coarse_resolution"] = ivec_json(st.coarse_resolution);
    j["coarse_cells"] = st.coarse_cells;
    j["subgrids"] = st.subgrids;
    j["fine_cells"] = st.fine_cells;
    j["voxels"] = st.voxels;
    j["empty_voxels"] = st.empty_voxels;
    j["tris_per_voxel"] = {{"min", st.tris_min},
                           {"mean", st.tris_mean},
                           {"max", st.tris_max},
                           {"mean_all_voxels", st.tris_mean_all}};
    nlohmann::json hist = nlohmann::json::object();
    for (std::size_t k = 0; k < st.histogram.size(); ++k)
        if (st.histogram[k]) hist[histogram_bucket_label(k)] = st.histogram[k];
    j["tris_per_voxel_histogram"] = hist;
    j["voxels_over_budget"] = st.voxels_over_budget;
    j["subgrids_at_resolution_cap"] = report.subgrids_at_cap;
    j["subgrids_point_singular"] = report.subgrids_point_singular;
    nlohmann::json worst = nlohmann::json::array();
    for (const OverBudgetCell& o : report.worst) {
        worst.push_back({{"triangles", o.triangles},
                         {"coarse_cell", ivec_json(o.coarse_cell)},
                         {"subgrid", o.subgrid},
                         {"fine_cell", ivec_json(o.fine_cell)},
                         {"box_min", vec_json(o.box_min)},
                         {"box_max", vec_json(o.box_max)},
                         {"shared_vertex", vec_json(o.shared_vertex)},
                         {"shared_vertex_triangles", o.shared_vertex_triangles},
                         {"reason", o.reason}});
    }
    j["over_budget_worst"] = worst;
    j["references"] = st.references;
    j["bytes"] = st.cells_bytes + st.subgrids_bytes + st.references_bytes;
    j["bytes_per_section"] = {{"cells", st.cells_bytes},
                              {"subgrids", st.subgrids_bytes},
                              {"references", st.references_bytes},
                              {"triangles", scene.geometry.triangles.size() * sizeof(Triangle)}};
    j["file_bytes"] = file_bytes;
    j["delta"] = grid.delta;
    AssignCounters all = report.coarse_counters;
    all += report.fine_counters;
    const uint64_t pre = all.accepted_inside + all.accepted_vertex;
    const uint64_t rejected = all.rejected_plane;
    j["overlap_decisions"] = {
        {"candidates", all.candidates},
        {"prefilter_accepted", pre},
        {"prefilter_rejected", rejected},
        {"cgal_tests", all.exact_tests},
        {"cgal_accepted", all.exact_accepted},
        {"cgal_fraction", all.candidates ? static_cast<double>(all.exact_tests) / all.candidates : 0.0},
        {"refinement_steps", report.refinement_steps},
        {"probed_steps", report.probed_steps}};
    j["build_seconds"] = report.seconds;
    j["build_phase_seconds"] = {{"coarse", report.coarse_seconds},
                                {"subgrids", report.subgrid_seconds},
                                {"assembly", report.assembly_seconds}};
    return j;
}

std::string build_stats_text(const LoadedScene& scene, const TwoLevelGrid& grid,
                             const BuildReport& report, std::size_t file_bytes) {
    const GridStats st = compute_grid_stats(grid, grid.budget);
    AssignCounters all = report.coarse_counters;
    all += report.fine_counters;
    std::string s;
    s += fmt::format("triangles   {} in, {} degenerate removed, {} casters, {} ground\n",
                     scene.triangles_in, scene.degenerate_removed, casters_of(scene),
                     scene.ground_triangles);
    s += fmt::format("grid        coarse {}x{}x{}, {} sub-grids, {} voxels ({} empty), {} references\n",
                     st.coarse_resolution.x, st.coarse_resolution.y, st.coarse_resolution.z,
                     st.subgrids, st.voxels, st.empty_voxels, st.references);
    s += fmt::format("per voxel   min {} / mean {:.2f} / max {} triangles (non-empty), budget {}\n",
                     st.tris_min, st.tris_mean, st.tris_max, grid.budget);
    s += "histogram  ";
    for (std::size_t k = 0; k < st.histogram.size(); ++k)
        if (st.histogram[k]) s += fmt::format(" [{}]:{}", histogram_bucket_label(k), st.histogram[k]);
    s += "\n";
    if (st.voxels_over_budget) {
        s += fmt::format("over budget {} voxels ({} sub-grids at the resolution cap, {} stopped where "
                         "triangles meet at one point)\n",
                         st.voxels_over_budget, report.subgrids_at_cap, report.subgrids_point_singular);
        const OverBudgetCell& w = report.worst.front();
        s += fmt::format("  worst     {} triangles near ({:.4g}, {:.4g}, {:.4g}): {}\n", w.triangles,
                         w.shared_vertex.x, w.shared_vertex.y, w.shared_vertex.z, w.reason);
    } else {
        s += "over budget none\n";
    }
    s += fmt::format("exactness   {} candidate pairs, {:.1f}% decided by CGAL\n", all.candidates,
                     all.candidates ? 100.0 * static_cast<double>(all.exact_tests) / all.candidates : 0.0);
    s += fmt::format("size        {} bytes of grid, {} bytes of file; built in {:.3f} s\n",
                     st.cells_bytes + st.subgrids_bytes + st.references_bytes, file_bytes, report.seconds);
    return s;
}

}  // namespace gridshadow
