#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "view.hpp"

namespace gridshadow {
namespace {

// The shading pass finds each pixel's visible point on the ray pixel_rays() gives it, where the
// G-buffer pass rasterized with clip_from_world(): the two must be one projection, or points
// slide off the triangles the G-buffer saw at the pixel.
TEST(View, PixelRaysPassThroughTheirPixelCentres) {
    Camera c;
    c.eye = {3.0f, -5.0f, 2.0f};
    c.target = {0.2f, 0.1f, 0.4f};
    c.fov_y_degrees = 35.0f;
    for (const glm::ivec2 size : {glm::ivec2(1024, 1024), glm::ivec2(640, 360), glm::ivec2(31, 97)}) {
        const glm::mat4 clip = c.clip_from_world(static_cast<float>(size.x) / size.y, 10.0f);
        const PixelRays r = c.pixel_rays(size.x, size.y);
        for (const glm::vec2 px : {glm::vec2(0.5f), glm::vec2(size) - 0.5f, glm::vec2(size.x - 0.5f, 0.5f),
                                   glm::vec2(0.3f, 0.7f) * glm::vec2(size)}) {
            const glm::vec3 d = r.corner + px.x * r.dx + px.y * r.dy;
            for (const float t : {0.5f, 1.0f, 3.0f}) {
                const glm::vec4 q = clip * glm::vec4(c.eye + t * d, 1.0f);
                const glm::vec2 window = (glm::vec2(q) / q.w * 0.5f + 0.5f) * glm::vec2(size);
                EXPECT_NEAR(window.x, px.x, 2e-3f * size.x / 1024.0f + 1e-3f) << size.x << "x" << size.y;
                EXPECT_NEAR(window.y, px.y, 2e-3f * size.y / 1024.0f + 1e-3f) << size.x << "x" << size.y;
            }
        }
    }
}

}  // namespace
}  // namespace gridshadow
