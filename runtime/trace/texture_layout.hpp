#pragma once
// How a flat array of texels is laid out in a texture (docs/design.md §5). Each array goes either
// into one texture buffer (fastest on llvmpipe, §8) or, when it exceeds the buffer limit, into a 2D
// texture array whose layers are the pages. Texels are always addressed by integer index through
// texelFetch; texel_coord() is the one definition of index -> (x, y, layer), and the GLSL
// gs_texel_coord() that glsl_layout_defines() describes mirrors it bit for bit.

#include <cstddef>
#include <cstdint>
#include <string>

#include "error.hpp"

#include <glm/vec3.hpp>

namespace gridshadow {

/// Texture limits the packer believes (queried from the context, or lowered for tests).
struct TextureLimits {
    int64_t max_buffer_texels = 0;  ///< GL_MAX_TEXTURE_BUFFER_SIZE
    int max_size = 0;               ///< GL_MAX_TEXTURE_SIZE (texels a side)
    int max_layers = 0;             ///< GL_MAX_ARRAY_TEXTURE_LAYERS
    /// Not a texture limit but the context's other limit the packing answers to: loop
    /// iterations after which the driver ends a shader invocation's loops (loop_cap.hpp), 0
    /// where none is known.
    int loop_cap = 0;
    /// The context's `precise` arithmetic is IEEE (correctly rounded division, no contraction):
    /// llvmpipe and softpipe. There the walk's t values are the CPU mirror's bit for bit, so it
    /// visits the mirror's cells and tests its triangles; elsewhere (division off by a few ulps)
    /// only its answers are the mirror's (docs/design.md §2, C5).
    bool ieee_arithmetic = false;
    /// The limits with a side of at most n texels and a buffer of at most n^2 texels.
    [[nodiscard]] TextureLimits capped(int n) const;
};

enum class TextureStorage : uint8_t { buffer, array2d };

/// Layout of one flat array.
struct TextureLayout {
    TextureStorage storage = TextureStorage::buffer;
    int64_t texels = 0;  ///< array length in texels (>= 1: empty arrays get one dummy texel)
    int x_bits = 0;      ///< array2d: width = 2^x_bits
    int y_bits = 0;      ///< array2d: height = 2^y_bits
    int layers = 1;      ///< array2d: layer count; buffer: 1
    [[nodiscard]] int width() const { return 1 << x_bits; }
    [[nodiscard]] int height() const { return 1 << y_bits; }
    /// Texture pages this array occupies (layers, or 1 for a buffer).
    [[nodiscard]] int pages() const { return layers; }
};


/// Chooses the layout of an array of `texels` texels; throws TextureLimitError naming `what` and
/// the numbers when it cannot fit the limits.
[[nodiscard]] TextureLayout choose_texture_layout(int64_t texels, const TextureLimits& limits,
                                                  const std::string& what);

/// Index -> (x, y, layer) for an array2d layout.
[[nodiscard]] inline glm::ivec3 texel_coord(int64_t index, const TextureLayout& l) {
    const auto i = static_cast<uint32_t>(index);
    return {static_cast<int>(i & ((1u << l.x_bits) - 1u)),
            static_cast<int>((i >> l.x_bits) & ((1u << l.y_bits) - 1u)),
            static_cast<int>(i >> (l.x_bits + l.y_bits))};
}

/// "#define GS_<NAME>_BUFFER 0|1", "_XBITS", "_YBITS" lines for the shader.
[[nodiscard]] std::string glsl_layout_defines(const std::string& name, const TextureLayout& l);

}  // namespace gridshadow
