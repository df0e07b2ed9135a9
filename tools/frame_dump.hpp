#pragma once
// --dump DIR: the frame as NumPy arrays for verification by any tool (README, "Dumps").

#include <filesystem>
#include <string>

#include "grid.hpp"
#include "shadow_renderer.hpp"

namespace gridshadow {

/// Writes position.npy, triangle.npy, shadow.npy, triangles.npy, caster.npy and meta.json into
/// `dir` (created if missing). Throws InputError naming the file on failure.
void write_frame_dump(const std::filesystem::path& dir, const FrameImages& frame,
                      const SceneGeometry& scene, const RenderSettings& settings, int max_texture_size);

}  // namespace gridshadow

namespace gridshadow {

/// A dump read back: the frame, the scene, and how it was lit and seen.
struct FrameDump {
    FrameImages frame;
    SceneGeometry scene;
    Light light;
    glm::vec3 eye{0.0f};
    std::string method;
    int max_texture_size = 0;
};

/// Reads a --dump directory, checking every array's dtype and shape against the others.
/// Throws InputError("file: reason").
[[nodiscard]] FrameDump read_frame_dump(const std::filesystem::path& dir);

}  // namespace gridshadow
