#include <gridshadow/build.hpp>

#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "bvh_build.hpp"
#include "degenerate.hpp"
#include "error.hpp"
#include "grid.hpp"
#include "grid_builder.hpp"
#include "scene.hpp"

namespace gridshadow {

namespace {

BuildOptions build_options(const BuildSettings& s) {
    if (s.budget < 1) throw InputError("mesh: the triangle budget must be at least 1");
    if (s.uniform_resolution < 0) throw InputError("mesh: the uniform resolution must not be negative");
    BuildOptions opt;
    opt.budget = s.budget;
    opt.uniform_resolution = s.uniform_resolution;
    if (s.coarse_density) {
        if (!(*s.coarse_density > 0.0) || !std::isfinite(*s.coarse_density))
            throw InputError(fmt::format("mesh: the coarse density {} is not a positive number", *s.coarse_density));
        opt.coarse_density = *s.coarse_density;
    }
    if (s.max_memory_bytes > 0) opt.max_memory_bytes = s.max_memory_bytes;
    opt.progress = s.progress;
    return opt;
}

ShadowGrid build(GridScene gs, const BuildSettings& settings, std::optional<SceneCounts> counts = std::nullopt) {
    const BuildOptions options = build_options(settings);
    if (settings.single_cell || settings.bvh) {
        gs.grid = single_cell_grid(gs.scene);
        double seconds = 0.0;
        if (settings.bvh) gs.bvh = build_bvh(gs.scene, {}, &seconds);
        return ShadowGrid(std::make_shared<const GridScene>(std::move(gs)), seconds, counts);
    }
    BuildReport report;
    gs.grid = build_grid(gs.scene, options, report);
    return ShadowGrid(std::make_shared<const GridScene>(std::move(gs)), report.seconds, counts);
}

}  // namespace

ShadowGrid build_shadow_grid(const MeshView& mesh, const BuildSettings& settings) {
    if (mesh.positions.size() % 3 != 0)
        throw InputError(fmt::format("mesh: {} position floats is not a multiple of 3", mesh.positions.size()));
    if (mesh.indices.size() % 3 != 0)
        throw InputError(fmt::format("mesh: {} indices is not a multiple of 3", mesh.indices.size()));
    const std::size_t vertices = mesh.positions.size() / 3, triangles = mesh.indices.size() / 3;
    if (!mesh.casters.empty() && mesh.casters.size() != triangles)
        throw InputError(fmt::format("mesh: {} caster flags for {} triangles", mesh.casters.size(), triangles));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const float c = mesh.positions[i];
        if (!std::isfinite(c) || std::abs(c) > kMaxCoordinate)
            throw InputError(fmt::format("mesh: vertex {} has coordinate {} (must be finite, at most 2^60 in magnitude)",
                                         i / 3, c));
    }
    GridScene gs;
    gs.scene.triangles.resize(triangles);
    gs.scene.caster.resize(triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh.indices[3 * t + static_cast<std::size_t>(k)];
            if (v >= vertices)
                throw InputError(fmt::format("mesh: triangle {} uses vertex {}, but there are {} vertices", t, v, vertices));
            gs.scene.triangles[t][k] = glm::vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
        }
        // A degenerate triangle keeps its id (the caller's) and is never listed: it blocks no ray.
        const bool casts = mesh.casters.empty() || mesh.casters[t] != 0;
        gs.scene.caster[t] = casts && !is_exactly_degenerate(gs.scene.triangles[t]) ? 1 : 0;
    }
    return build(std::move(gs), settings);
}

ShadowGrid build_shadow_grid(const std::filesystem::path& input, const FileSettings& file, const BuildSettings& settings) {
    MeshSceneOptions options;
    if (file.y_up) options.up = *file.y_up ? UpAxis::y : UpAxis::z;
    options.ground = file.ground;
    if (settings.max_memory_bytes > 0) options.max_memory_bytes = settings.max_memory_bytes;
    LoadedScene loaded = load_scene_input(input, options);
    GridScene gs;
    gs.scene = std::move(loaded.geometry);
    return build(std::move(gs), settings, loaded.imported ? std::optional<SceneCounts>(loaded.counts) : std::nullopt);
}

ShadowGrid rebuild_shadow_grid(const ShadowGrid& grid, const BuildSettings& settings) {
    GridScene gs;
    gs.scene = grid.data().scene;
    return build(std::move(gs), settings, grid.scene_counts());
}

}  // namespace gridshadow
