// compare_shadow_mask MASK.png DUMP_DIR: an application's shadow mask (8-bit grey, top row first:
// 255 lit, 0 shadowed or facing away, 128 no geometry) against gridshadow-render's frame of the
// same view (--dump: shadow.npy codes 0 lit, 1 shadowed, 2 facing away, 255 no geometry). Prints
// the counts and exits 1 where any pixel differs or the sizes differ.
#include <cstdio>
#include <memory>

#include <stb_image.h>

#include "frame_dump.hpp"

int main(int argc, char** argv) try {
    if (argc != 3) {
        std::fprintf(stderr, "usage: compare_shadow_mask MASK.png DUMP_DIR\n");
        return 2;
    }
    int w = 0, h = 0, channels = 0;
    const std::unique_ptr<unsigned char, void (*)(void*)> mask(stbi_load(argv[1], &w, &h, &channels, 1), stbi_image_free);
    if (!mask) {
        std::fprintf(stderr, "error: %s: cannot read the PNG\n", argv[1]);
        return 1;
    }
    const gridshadow::FrameDump dump = gridshadow::read_frame_dump(argv[2]);
    if (w != dump.frame.width || h != dump.frame.height) {
        std::fprintf(stderr, "error: %s is %dx%d, the dump %dx%d\n", argv[1], w, h, dump.frame.width, dump.frame.height);
        return 1;
    }
    std::size_t differ = 0, lit = 0, dark = 0, empty = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint8_t code = dump.frame.shadow[static_cast<std::size_t>(y) * w + x];
            const unsigned char m = mask.get()[static_cast<std::size_t>(y) * w + x];
            const int want = code == 0 ? 255 : code == 1 || code == 2 ? 0 : code == 255 ? 128 : -1;
            differ += m != want;
            lit += want == 255;
            dark += want == 0;
            empty += want == 128;
        }
    std::printf("%zu of %d pixels differ (gridshadow-render: %zu lit, %zu shadowed, %zu without geometry)\n", differ, w * h,
                lit, dark, empty);
    return differ == 0 && lit > 0 && dark > 0 ? 0 : 1;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
