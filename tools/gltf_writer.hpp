#pragma once
// A small glTF 2.0 writer for the scenes gridshadow makes itself: the bench's multi-object scenes
// (gridshadow-scenes) and the tests' files, good and deliberately broken. Positions and indices
// only, one material colour per mesh; nodes with names, matrices, children and a mesh.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace gridshadow {

struct GltfMesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    /// Optional, one per position: the NORMAL attribute.
    std::vector<glm::vec3> normals;
    /// glTF primitive mode: 4 triangles, 0 points, 1 lines.
    int mode = 4;
    /// The material's baseColorFactor (RGB, alpha 1).
    glm::vec3 color{0.8f};
};

struct GltfNode {
    std::string name;
    glm::mat4 matrix{1.0f};
    std::optional<std::size_t> mesh;
    std::vector<std::size_t> children;
};

struct GltfDocument {
    std::vector<GltfMesh> meshes;
    std::vector<GltfNode> nodes;
    /// The scene's root nodes (default: every node that is nobody's child).
    std::vector<std::size_t> roots;
};

enum class GltfContainer {
    glb,       ///< one binary file
    embedded,  ///< .gltf with the buffer as a base64 data: URI
    external,  ///< .gltf beside NAME.bin
};

/// The document's JSON and its binary buffer, for a caller that edits either before writing.
struct GltfParts {
    nlohmann::json json;
    std::vector<uint8_t> bin;
};
[[nodiscard]] GltfParts gltf_parts(const GltfDocument& doc);

/// Writes `parts` as `path` (.glb or .gltf, with NAME.bin beside it for `external`). Throws
/// std::runtime_error where a file cannot be written.
void write_gltf(const std::filesystem::path& path, const GltfParts& parts, GltfContainer container);

/// An axis-aligned box of 12 triangles, outward-facing, from `lo` to `hi`.
[[nodiscard]] GltfMesh box_mesh(const std::string& name, glm::vec3 lo, glm::vec3 hi, glm::vec3 color);

}  // namespace gridshadow
