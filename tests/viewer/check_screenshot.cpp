// gridshadow_check_screenshot: judges gridshadow-view screenshots for the CTest suite.
//
//   check_screenshot shadow IMAGE     the ground shows a shadow next to lit ground
//   check_screenshot hud IMAGE        imgui's panel (dark background, light text) is top left
//   check_screenshot match A B        the same picture: no channel differs by more than 1
//   check_screenshot differ A B       at least 1 % of the pixels differ
//
// Exit status 0 when the property holds, 1 when it does not (with numbers on stdout), 2 on bad
// arguments or unreadable images. Colours follow shaders/shade.frag: ground albedo (0.78, 0.80,
// 0.83), ambient 0.18, so shadowed ground is a neutral grey of about 36/255, lit ground a brighter
// neutral grey, the background (0.16, 0.18, 0.22) is bluish and the teapot orange.
#include <stb_image.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace {

struct Image {
    int width = 0, height = 0;
    std::unique_ptr<unsigned char, void (*)(void*)> pixels{nullptr, stbi_image_free};
    [[nodiscard]] const unsigned char* at(int x, int y) const {
        return pixels.get() + (static_cast<std::size_t>(y) * width + x) * 3;
    }
};

Image load(const char* path) {
    Image im;
    int channels = 0;
    im.pixels.reset(stbi_load(path, &im.width, &im.height, &channels, 3));
    if (!im.pixels) {
        std::fprintf(stderr, "error: %s: %s\n", path, stbi_failure_reason());
        std::exit(2);
    }
    return im;
}

int spread(const unsigned char* p) {
    return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
}

// Where the HUD panel may be (imgui window at (8, 8), 370 wide): left out of the shadow count.
constexpr int kHudRight = 390;

int check_shadow(const Image& im) {
    long shadowed = 0, lit = 0, total = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = kHudRight; x < im.width; ++x) {
            const unsigned char* p = im.at(x, y);
            ++total;
            // The ground's grey is slightly blue (b >= g >= r) by ~6 % of its brightness; the
            // background is bluer, the teapot orange.
            const int v = p[1];
            if (!(p[2] >= p[1] && p[1] >= p[0]) || p[2] - p[0] > v / 10 + 3) continue;
            if (v >= 28 && v <= 44) ++shadowed;
            if (v >= 100) ++lit;
        }
    const double fs = static_cast<double>(shadowed) / static_cast<double>(total);
    const double fl = static_cast<double>(lit) / static_cast<double>(total);
    std::printf("shadow: %ld shadowed-ground pixels (%.2f %%), %ld lit-ground pixels (%.2f %%) of %ld\n",
                shadowed, 100.0 * fs, lit, 100.0 * fl, total);
    // The teapot's shadow covers a few percent of a 1280x720 frame, lit ground most of the rest.
    return fs >= 0.01 && fl >= 0.05 ? 0 : 1;
}

int check_hud(const Image& im) {
    // Below the title bar, inside the panel's first lines of text.
    const int x0 = 16, x1 = std::min(360, im.width), y0 = 30, y1 = std::min(150, im.height);
    long dark = 0, bright = 0, total = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const unsigned char* p = im.at(x, y);
            ++total;
            if (std::max({p[0], p[1], p[2]}) <= 30 && spread(p) <= 6) ++dark;      // window background
            if (std::min({p[0], p[1], p[2]}) >= 170 && spread(p) <= 30) ++bright;  // text
        }
    const double fd = static_cast<double>(dark) / static_cast<double>(std::max(total, 1L));
    const double fb = static_cast<double>(bright) / static_cast<double>(std::max(total, 1L));
    std::printf("hud: %.1f %% panel-dark, %.1f %% text-bright pixels in [%d,%d)x[%d,%d)\n", 100.0 * fd,
                100.0 * fb, x0, x1, y0, y1);
    return fd >= 0.5 && fb >= 0.01 ? 0 : 1;
}

long count_differences(const Image& a, const Image& b, int& max_diff) {
    long n = 0;
    max_diff = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const unsigned char *p = a.at(x, y), *q = b.at(x, y);
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int{p[c]} - int{q[c]}));
            max_diff = std::max(max_diff, d);
            n += d > 0;
        }
    return n;
}

int usage() {
    std::fprintf(stderr, "usage: check_screenshot shadow|hud IMAGE | match|differ A B\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) return usage();
    const std::string mode = argv[1];
    if (mode == "shadow" && argc == 3) return check_shadow(load(argv[2]));
    if (mode == "hud" && argc == 3) return check_hud(load(argv[2]));
    if ((mode == "match" || mode == "differ") && argc == 4) {
        const Image a = load(argv[2]), b = load(argv[3]);
        if (a.width != b.width || a.height != b.height) {
            std::printf("%s: sizes differ (%dx%d vs %dx%d)\n", mode.c_str(), a.width, a.height, b.width, b.height);
            return mode == "match" ? 1 : 0;
        }
        int max_diff = 0;
        const long n = count_differences(a, b, max_diff);
        const double f = static_cast<double>(n) / (static_cast<double>(a.width) * a.height);
        std::printf("%s: %ld pixels differ (%.3f %%), largest channel difference %d\n", mode.c_str(), n,
                    100.0 * f, max_diff);
        // One level of rounding is allowed: the lit shading's last bit differs between an OSMesa
        // and a GLX context in a few scattered pixels, while a wrong shadow decision changes a
        // pixel by far more than that.
        return mode == "match" ? (max_diff <= 1 ? 0 : 1) : (f >= 0.01 ? 0 : 1);
    }
    return usage();
}
