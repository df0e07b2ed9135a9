#pragma once
// An independent scan of a glTF 2.0 file (.gltf with external or embedded buffers, .glb) before
// assimp reads it, as mesh_scan.hpp is for OpenMesh (docs/design.md §8): assimp accepts some
// broken files quietly (a required extension it ignores, a hierarchy with a cycle), so the
// container, the JSON, the hierarchy and every accessor's extent are checked here first, each
// refusal one line naming the file.

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace gridshadow {

/// What the scan counted, for the statistics.
struct GltfScan {
    std::size_t nodes = 0;
    std::size_t meshes = 0;
    std::size_t primitives = 0;
    /// Bytes the accessors the meshes use hold: what assimp will copy out.
    std::uint64_t accessor_bytes = 0;
    /// Triangles the default scene places, every instance counted: what the import must deliver.
    std::uint64_t triangles = 0;
};

/// Deepest node hierarchy accepted (glTF sets none; real scenes stay far below).
inline constexpr int kMaxGltfDepth = 256;

/// Whether `path` names a glTF file by its extension (.gltf or .glb, any case).
[[nodiscard]] bool is_gltf_path(const std::filesystem::path& path);

/// Scans `path`; throws InputError("path: reason") for a truncated or malformed GLB container,
/// JSON that is not glTF 2.0, a required extension that changes geometry, a node hierarchy that
/// is not a forest or is deeper than kMaxGltfDepth, a buffer shorter than its byteLength (a
/// missing or short .bin, an embedded data URI), a bufferView beyond its buffer, an accessor
/// beyond its bufferView, an index beyond its primitive's vertices, a triangle list whose
/// corners are not a multiple of 3, and buffers or accessors whose data would take more than
/// `max_memory_bytes`.
[[nodiscard]] GltfScan scan_gltf(const std::filesystem::path& path, std::uint64_t max_memory_bytes);

}  // namespace gridshadow
