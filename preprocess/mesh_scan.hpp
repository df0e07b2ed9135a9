#pragma once
// Independent, light parsers for the mesh files OpenMesh reads. OpenMesh fails quietly
// (docs/design.md §8): it drops faces, skips unparsable vertices and misreads some valid-looking
// files without an error. The scan walks each file the way OpenMesh's reader does, refuses
// everything that reader would get wrong, and counts what it must deliver, so the loader can check
// every face arrived.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace gridshadow {

enum class MeshFormat { obj, off, ply, stl };

/// The format named by the file extension (case-insensitive: .obj .off .ply .stl), or nullopt.
[[nodiscard]] std::optional<MeshFormat> mesh_format_from_extension(
    const std::filesystem::path& path);

/// What a mesh file holds, counted without OpenMesh.
struct MeshScan {
    std::size_t faces = 0;      ///< faces (polygons), including repeated-index triangles
    std::size_t triangles = 0;  ///< triangles after fan triangulation (a k-gon gives k-2)
    /// Triangles with a repeated vertex index (STL: two vertices OpenMesh merges), which OpenMesh
    /// drops silently; polygons with a repeated index are refused instead.
    std::size_t repeated_index_triangles = 0;
};

/// Scans the file as `format`. Throws InputError("path: [line N: ]reason") for a file OpenMesh
/// would read incompletely or wrongly: missing or empty file, bad header, non-numeric or
/// non-finite number, index out of range, face with fewer than 3 vertices, polygon with a
/// repeated index, declared counts the file cannot hold, truncation, trailing data, and layouts
/// OpenMesh is known to misread.
[[nodiscard]] MeshScan scan_mesh(const std::filesystem::path& path, MeshFormat format);

/// Scans the bytes of a mesh file held in memory, exactly as scan_mesh scans the file; `name`
/// prefixes the messages in place of the path. (The fuzz targets' entry point.)
[[nodiscard]] MeshScan scan_mesh_data(std::string_view data, const std::string& name,
                                      MeshFormat format);

}  // namespace gridshadow
