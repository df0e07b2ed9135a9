// docs/design.md §5: the packer's layouts respect the limits and address every texel exactly once.
#include <gtest/gtest.h>

#include <set>

#include "error.hpp"
#include "texture_layout.hpp"

namespace gridshadow {
namespace {

const TextureLimits kLlvmpipe{134217728, 16384, 2048};

TEST(TextureLayout, SmallArraysUseOneBuffer) {
    const TextureLayout l = choose_texture_layout(1000, kLlvmpipe, "cells");
    EXPECT_EQ(l.storage, TextureStorage::buffer);
    EXPECT_EQ(l.pages(), 1);
    EXPECT_EQ(choose_texture_layout(0, kLlvmpipe, "x").texels, 1);
}

TEST(TextureLayout, OverrideForcesManyPagesAndEveryTexelMapsOnce) {
    const TextureLimits tiny = kLlvmpipe.capped(64);
    EXPECT_EQ(tiny.max_size, 64);
    EXPECT_EQ(tiny.max_buffer_texels, 4096);
    for (int64_t n : {4096, 4097, 10000, 50000}) {
        const TextureLayout l = choose_texture_layout(n, tiny, "references");
        if (n <= 4096) {
            EXPECT_EQ(l.storage, TextureStorage::buffer);
            continue;
        }
        EXPECT_EQ(l.storage, TextureStorage::array2d);
        EXPECT_LE(l.width(), 64);
        EXPECT_LE(l.height(), 64);
        EXPECT_GE(int64_t{l.width()} * l.height() * l.layers, n);
        EXPECT_GT(l.layers, 1) << n;
        std::set<std::tuple<int, int, int>> seen;
        for (int64_t i = 0; i < n; ++i) {
            const glm::ivec3 c = texel_coord(i, l);
            ASSERT_GE(c.x, 0);
            ASSERT_LT(c.x, l.width());
            ASSERT_LT(c.y, l.height());
            ASSERT_LT(c.z, l.layers);
            ASSERT_TRUE(seen.insert({c.x, c.y, c.z}).second) << "texel " << i << " aliases another";
        }
    }
}

TEST(TextureLayout, TooLargeIsRefusedWithTheNumbers) {
    const TextureLimits small{4096, 64, 4};
    try {
        (void)choose_texture_layout(64 * 64 * 4 + 1, small, "triangles");
        FAIL();
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("triangles"), std::string::npos);
        EXPECT_NE(m.find("16385"), std::string::npos) << m;
        EXPECT_NE(m.find("16384"), std::string::npos) << m;
    }
}

TEST(TextureLayout, DefinesDescribeTheLayout) {
    const TextureLayout l = choose_texture_layout(10000, kLlvmpipe.capped(64), "REFS");
    const std::string d = glsl_layout_defines("REFS", l);
    EXPECT_NE(d.find("#define GS_REFS_BUFFER 0"), std::string::npos);
    EXPECT_NE(d.find("#define GS_REFS_XBITS 6"), std::string::npos);
    EXPECT_NE(d.find("#define GS_REFS_YBITS 6"), std::string::npos);
}

}  // namespace
}  // namespace gridshadow
