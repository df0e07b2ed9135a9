#pragma once
// Test scenes grouped by property, and helpers to render them and check the result exactly.

#include <functional>
#include <optional>
#include <string>

#include "cpu_traverse.hpp"
#include "grid.hpp"
#include "render_inputs.hpp"
#include "shadow_check.hpp"
#include "shadow_renderer.hpp"
#include "soft_shadow_check.hpp"

namespace gridshadow::test {

/// Scene by name: "teapot", "five_cubes" (closed), "slivers" (many long thin triangles),
/// "sheet" (open, wavy, dyadic coordinates), "touching" (two cubes sharing a face), each
/// standing on a receiving ground plane; "stadium" (the teapot on a caster ground 20 diagonals
/// wide: sub-grids with shared lists and tight boxes); "rock" (a closed bumpy sphere of 3,696
/// small triangles, as a scanned object: concave creases, self-shadowing).
[[nodiscard]] SceneGeometry verification_scene(const std::string& name);

/// Bounds of the casters other than the ground (the last two triangles of every verification
/// scene): what the camera and the default light frame, also when the ground casts.
[[nodiscard]] Bounds focus_bounds(const SceneGeometry& scene);

/// world = translate + rotate(axis (1,2,3), degrees) * scale * p, rounded to float; degenerate
/// results are dropped.
[[nodiscard]] SceneGeometry transformed(const SceneGeometry& s, glm::dvec3 translate, double scale,
                                        double degrees);
/// The same transform for a point and for a direction.
[[nodiscard]] glm::vec3 transform_point(glm::vec3 p, glm::dvec3 translate, double scale, double degrees);
[[nodiscard]] glm::vec3 transform_direction(glm::vec3 d, double degrees);

struct VerifyRun {
    Method method = Method::twolevel;
    uint32_t budget = 16;
    int uniform_resolution = 16;
    int max_texture_size = 0;  ///< 0: the context's limits
    int size = 128;
    std::optional<Light> light;   ///< default: above and to the side
    std::optional<Camera> camera; ///< default: frames the casters
    std::optional<std::string> shader_dir;  ///< broken variants: shaders read from here
    int emulate_loop_cap = 0;  ///< RenderSettings::emulate_loop_cap
    /// Test-only edit of the built grid before packing (broken variants).
    void (*edit_grid)(GridScene&) = nullptr;
    /// Extra textures the replacement shaders need (RenderHooks::extra_bindings).
    std::function<void(const ShaderProgram&, const PackedScene&)> extra_bindings;
    CheckOptions check;  ///< the bands the frame is judged with
    float margin_scale = 1.0f;  ///< BuildOptions::margin_scale (0: a grid without margins)
    /// Receives ShadowRenderer::last_unfinished_pixels() of the frame, where given.
    unsigned* gpu_unfinished = nullptr;
    /// An area light's frame (render_and_check_soft): RenderSettings::samples, first_sample,
    /// beam_test, and the bands it is judged with.
    int samples = 16;
    int first_sample = 0;
    bool beam_test = true;
    SoftCheckOptions soft_check;
};

/// The frame of `run` rendered offscreen (a context must be current) as a dump of itself.
[[nodiscard]] FrameDump render_dump(const SceneGeometry& scene, const VerifyRun& run);

/// Renders `scene` offscreen (a context must be current) and checks the frame exactly.
[[nodiscard]] CheckReport render_and_check(const SceneGeometry& scene, const VerifyRun& run);
/// The same for an area light (run.light), every sample checked (check_soft_dump).
[[nodiscard]] SoftCheckReport render_and_check_soft(const SceneGeometry& scene, const VerifyRun& run);

/// A directory holding the shipped shaders with `replacements` (file name -> path of a
/// test-only file) swapped in.
[[nodiscard]] std::string shader_dir_with(const std::vector<std::pair<std::string, std::string>>& replacements,
                                          const std::string& tag);

/// As shader_dir_with, with shipped shader `name` patched by `patch`: each "//- LINE" in the
/// patch names one line of the shader exactly (it must occur once) and the lines after it replace
/// it. Broken variants so carry only what they break, and fail loudly if the shader changes.
[[nodiscard]] std::string shader_dir_with_patch(const std::string& name, const std::string& patch,
                                                const std::string& tag);

/// The same for a patch of several shaders: "//@ FILE" lines pick the shader the edits after them
/// apply to (`first_file` before any), and every `substitutions` key in the patch is replaced by
/// its value first (a model's parameters).
[[nodiscard]] std::string shader_dir_with_patches(const std::string& patch, const std::string& tag,
                                                  const std::vector<std::pair<std::string, std::string>>& substitutions,
                                                  const std::string& first_file = "");

}  // namespace gridshadow::test
