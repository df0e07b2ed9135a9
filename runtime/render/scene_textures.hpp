#pragma once
// GL side of the texture packing: uploads a PackedScene verbatim into texture buffers or 2D
// texture arrays (nearest filtering, no mipmaps, integer texelFetch only) and binds them.
//
// | array     | format   | texels per record | storage when it fits a buffer | else          |
// |-----------|----------|-------------------|-------------------------------|---------------|
// | cells     | RG32UI   | 1 per cell        | usamplerBuffer                | usampler2DArray |
// | subgrids  | RGBA32UI | 3 per sub-grid    | usamplerBuffer                | usampler2DArray |
// | ref_tris  | RGBA32F  | 3 per reference   | samplerBuffer                 | sampler2DArray  |
// | tris      | RGBA32F  | 1 per triangle    | samplerBuffer                 | sampler2DArray  |
// | nodes     | RGBA32UI | 4 per BVH node    | usamplerBuffer                | usampler2DArray |
//
// A grid uses the first four, the BVH peer nodes, ref_tris and tris (PackedScene::arrays()).
// Index -> (x, y, layer) is texel_coord() (texture_layout.hpp), mirrored by fetch.glsl.

#include <glad/gl.h>

#include <string>
#include <vector>

#include "scene_packing.hpp"
#include "texture_layout.hpp"

namespace gridshadow {

class ShaderProgram;

/// The limits the current context reports.
[[nodiscard]] TextureLimits query_texture_limits();

class SceneTextures {
public:
    /// Uploads `packed`; requires a current context. Every binding the upload changes is restored.
    explicit SceneTextures(const PackedScene& packed);
    ~SceneTextures();
    SceneTextures(const SceneTextures&) = delete;
    SceneTextures& operator=(const SceneTextures&) = delete;

    /// Binds the arrays (at most four) to texture units first_unit, first_unit+1, ... and points
    /// the program's samplers (gs_cells, gs_subgrids, gs_ref_tris, gs_tris; or gs_nodes,
    /// gs_ref_tris, gs_tris) at them.
    void bind(const ShaderProgram& program, int first_unit) const;
    /// Binds the arrays to texture units first_unit, ...; the active texture unit is left as it was.
    void bind_units(int first_unit) const;
    /// Points `program`'s samplers at units first_unit, ... (glProgramUniform: the program need
    /// not be current).
    void point_samplers(GLuint program, int first_unit) const;
    /// Bytes the arrays take on the GPU.
    [[nodiscard]] std::size_t bytes() const { return bytes_; }

private:
    struct Texture {
        GLenum target = 0;
        GLuint texture = 0;
        GLuint buffer = 0;  // texture buffers only
        std::string sampler;
    };
    std::vector<Texture> textures_;
    std::size_t bytes_ = 0;
};

}  // namespace gridshadow
