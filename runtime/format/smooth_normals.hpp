#pragma once
// Shading normals for scenes that bring none (OBJ, STL, ...): per triangle corner, the
// angle-weighted average of the face normals around the corner's position, split at a crease
// angle (Thürmer and Wüthrich 1998's weights). Only the shading uses them; shadow rays, the facing
// rule and every exactness check stay on the geometric triangles (docs/design.md §2).

#include <vector>

#include <glm/vec3.hpp>

#include "grid.hpp"

namespace gridshadow {

/// Three unit normals per triangle (corner order), each oriented like its own triangle's face
/// normal. Corners meet where their positions are bitwise equal; a neighbour counts where its
/// face normal is within `crease_degrees` of the corner's own (either orientation: windings need
/// not agree). A degenerate triangle gets (0, 0, 0): the shader falls back to the plane.
[[nodiscard]] std::vector<glm::vec3> smooth_corner_normals(const SceneGeometry& scene, float crease_degrees);

}  // namespace gridshadow
