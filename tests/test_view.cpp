#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "view.hpp"

namespace gridshadow {
namespace {

/// The farthest, in pixels along either axis, that a point on one of `r`'s rays projects
/// (clip_from_world) from the pixel centre the ray was made for, over the corners and an inner
/// pixel at three depths.
float worst_slip(const Camera& c, glm::ivec2 size, const PixelRays& r) {
    const glm::mat4 clip = c.clip_from_world(static_cast<float>(size.x) / size.y, 10.0f);
    float worst = 0.0f;
    for (const glm::vec2 px : {glm::vec2(0.5f), glm::vec2(size) - 0.5f, glm::vec2(size.x - 0.5f, 0.5f),
                               glm::vec2(0.3f, 0.7f) * glm::vec2(size)}) {
        const glm::vec3 d = r.corner + px.x * r.dx + px.y * r.dy;
        for (const float t : {0.5f, 1.0f, 3.0f}) {
            const glm::vec4 q = clip * glm::vec4(c.eye + t * d, 1.0f);
            const glm::vec2 window = (glm::vec2(q) / q.w * 0.5f + 0.5f) * glm::vec2(size);
            worst = std::max({worst, std::abs(window.x - px.x), std::abs(window.y - px.y)});
        }
    }
    return worst;
}

// The shading pass finds each pixel's visible point on the ray pixel_rays() gives it, where the
// G-buffer pass rasterized with clip_from_world(): the two must be one projection, or points
// slide off the triangles the G-buffer saw at the pixel.
TEST(View, PixelRaysPassThroughTheirPixelCentres) {
    Camera c;
    c.eye = {3.0f, -5.0f, 2.0f};
    c.target = {0.2f, 0.1f, 0.4f};
    c.fov_y_degrees = 35.0f;
    for (const glm::ivec2 size : {glm::ivec2(1024, 1024), glm::ivec2(640, 360), glm::ivec2(31, 97)}) {
        SCOPED_TRACE(::testing::Message() << size.x << "x" << size.y);
        const PixelRays r = c.pixel_rays(size.x, size.y);
        EXPECT_LT(worst_slip(c, size, r), 2e-3f * static_cast<float>(std::min(size.x, size.y)) / 1024.0f + 1e-3f);
        // The measure bites: rays through the pixels' corners slip by half a pixel, and
        // a frame of swapped width and height slips wherever it is not square.
        PixelRays corners = r;
        corners.corner -= 0.5f * (r.dx + r.dy);
        EXPECT_GT(worst_slip(c, size, corners), 0.45f);
        if (size.x != size.y) {
            EXPECT_GT(worst_slip(c, size, c.pixel_rays(size.y, size.x)), 1.0f);
        }
    }
}

}  // namespace
}  // namespace gridshadow
