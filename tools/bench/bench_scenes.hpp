#pragma once
// The benchmark's scenes: what users render, and the cases that defeat uniform grids.

#include <string>
#include <vector>

#include "grid.hpp"
#include "view.hpp"

namespace gridshadow::bench {

struct BenchScene {
    std::string name;
    SceneGeometry geometry;
    Bounds focus;  ///< what the camera frames and the light is placed by (the detailed object)
};

/// "teapot" (meshes/teapot.obj), "five_cubes", "teapot_100k" and "teapot_1m" (finer
/// tessellations of meshes/teapot.bpt), "stadium" (the teapot on a ground 60 times its
/// size that casts too, so the grid must span it). Throws on unknown names.
[[nodiscard]] BenchScene make_bench_scene(const std::string& name, const std::string& source_dir);

/// The teapot tessellated at `level` (2 * 32 * level^2 triangles before degenerate ones are
/// dropped), without ground: for preprocess scaling runs.
[[nodiscard]] SceneGeometry teapot_casters(const std::string& source_dir, int level);

}  // namespace gridshadow::bench
