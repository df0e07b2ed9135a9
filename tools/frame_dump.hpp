#pragma once
// --dump DIR: the frame as NumPy arrays for verification by any tool (README, "Dumps").

#include <filesystem>
#include <string>
#include <vector>

#include <gridshadow/shadow_renderer.hpp>

#include "grid.hpp"

namespace gridshadow {

/// What one write_frame_dump() put on disk.
struct WrittenDump {
    std::filesystem::path dir;
    bool created_dir = false;  ///< `dir` did not exist before
    std::vector<std::filesystem::path> files;
};

/// Writes position.npy, ray_origin.npy, ray_t_max.npy, triangle.npy, shadow.npy, (with counters) cost.npy, (an area
/// light) samples.npy and sample_ray.npy, triangles.npy, caster.npy and meta.json into `dir` (created if missing), each file atomically. Throws
/// InputError naming the file on failure, after removing what it had written (and `dir` if it
/// made it): a dump is whole or absent, never a mix of this frame's files and missing ones.
WrittenDump write_frame_dump(const std::filesystem::path& dir, const FrameImages& frame,
                             const ShadowGrid& grid, const RenderSettings& settings, int max_texture_size);

/// Removes a dump's files (and its directory if write_frame_dump made it), for a caller whose
/// next output failed. Never throws.
void remove_dump(const WrittenDump& dump) noexcept;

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
    /// An area light: the frame's samples per pixel and its first sample (samples.npy's bits).
    int samples = 1;
    int first_sample = 0;
};

/// Reads a --dump directory, checking every array's dtype and shape against the others.
/// Throws InputError("file: reason").
[[nodiscard]] FrameDump read_frame_dump(const std::filesystem::path& dir);

}  // namespace gridshadow
