#pragma once
// Tessellation of bicubic Bezier patch files (the Newell teapot's teapot.bpt).

#include <array>
#include <string>
#include <vector>

namespace gridshadow {

/// A welded triangle mesh: vertices as printed "x y z" strings (6 decimals), 0-based faces.
/// Welding by the printed coordinates makes vertices along patch seams identical, so the mesh is
/// closed where the patches are; degenerate patches keep their repeated-vertex triangles.
struct PatchMesh {
    std::vector<std::string> vertices;
    std::vector<std::array<int, 3>> faces;
    std::size_t patches = 0;
};

/// Reads `path` (patch count, then per patch "3 3" and 16 control points) and tessellates each
/// patch into level x level quads (2 level^2 triangles). Throws std::runtime_error.
[[nodiscard]] PatchMesh tessellate_patch_file(const std::string& path, int level);

}  // namespace gridshadow
