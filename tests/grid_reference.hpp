#pragma once
// Test support: the brute-force exact reference for triangle-cell assignment, and generators of
// random and adversarial triangles.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::test {

/// Differences between a grid's lists and the brute-force CGAL test of every (caster, leaf voxel)
/// pair against the voxel box enlarged by its level's margin.
struct ReferenceDiff {
    uint64_t pairs_checked = 0;
    uint64_t missing = 0;  ///< the exact test says overlap, the grid does not list it
    uint64_t extra = 0;    ///< the grid lists it, the exact test says no overlap
    std::string first_problem;
};

[[nodiscard]] ReferenceDiff compare_with_exact_reference(const SceneGeometry& scene,
                                                         const TwoLevelGrid& grid);

/// Random triangles of size up to `max_size` inside [lo, hi].
[[nodiscard]] std::vector<Triangle> random_triangles(std::mt19937& rng, std::size_t n, glm::vec3 lo,
                                                     glm::vec3 hi, float max_size);

/// Triangles that stress a grid level: on its cell planes, touching cells only at a corner or an
/// edge, slivers, huge and tiny ones. All are clamped into [lo, hi].
[[nodiscard]] std::vector<Triangle> adversarial_triangles(std::mt19937& rng, const GridLevel& level,
                                                          std::size_t n_each, glm::vec3 lo,
                                                          glm::vec3 hi);

/// Shadow segments that stress a grid walk: random, axis-parallel, starting on cell corners,
/// running along cell edge lines, short ones, and from caster surface points upwards.
[[nodiscard]] std::vector<ShadowRay> stress_segments(const GridScene& gs, std::size_t n, uint32_t seed);

/// A scene of casters from a triangle list.
[[nodiscard]] SceneGeometry caster_scene(std::vector<Triangle> tris);

/// meshes/teapot.obj on a caster ground 20 diagonals wide (the "teapot in a stadium": the ground
/// spans every coarse cell, so sub-grids share it and hug the teapot).
[[nodiscard]] const SceneGeometry& teapot_stadium();

}  // namespace gridshadow::test
