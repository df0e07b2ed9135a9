#pragma once
/// \file
/// Camera and light: what the renderer looks from and shines from, as gridshadow's tools compute
/// them (a caller that uses the same values rasterizes the same pixels). The world is Z-up.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace gridshadow {

/// The view rays of a frame: the ray through window coordinates (x, y) (gl_FragCoord: pixel
/// centres at half-integers) leaves the eye along corner + x * dx + y * dy (not normalized).
struct PixelRays {
    glm::vec3 corner{0.0f}, dx{0.0f}, dy{0.0f};
};

/// A view given as the caller's matrices rather than a Camera: the eye and the pixel rays.
struct ViewRays {
    glm::vec3 eye{0.0f};
    PixelRays rays;
};

/// The eye and view rays of a perspective `world_from_clip` (the inverse of the caller's
/// view-projection) for a `width` x `height` frame, computed in double. Throws
/// std::invalid_argument for a projection without an eye (orthographic) or a singular matrix.
[[nodiscard]] ViewRays view_rays(const glm::mat4& world_from_clip, int width, int height);

struct Camera {
    glm::vec3 eye{3.0f, -5.0f, 3.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 0.0f, 1.0f};
    float fov_y_degrees = 40.0f;
    /// Clip-space transform for an image of aspect width / height; near and far enclose
    /// everything within `scene_radius` of `target`.
    [[nodiscard]] glm::mat4 clip_from_world(float aspect, float scene_radius) const;
    /// The rays of a `width` x `height` frame, the same projection as clip_from_world.
    [[nodiscard]] PixelRays pixel_rays(int width, int height) const;
};

/// What a light is: a point or a direction (hard shadows, one ray a pixel), or an area light whose
/// soft shadows a frame samples (RenderSettings::samples).
enum class LightShape {
    point,        ///< a point light at Light::value, or with Light::directional a direction
    sphere,       ///< a sphere of Light::radius centred at Light::value
    rect,         ///< the parallelogram Light::value + a edge_u + b edge_v, a, b in [0, 1]
    sun,          ///< directional: a disc of angular radius Light::radius (radians) around Light::value
};

struct Light {
    bool directional = false;
    /// Point light: its position (a sphere's centre, a rectangle's corner). Directional: the
    /// direction from the scene towards the light (the sun's centre).
    glm::vec3 value{0.0f, 0.0f, 10.0f};
    LightShape shape = LightShape::point;
    /// sphere: its radius; sun: its angular radius in radians (the real sun's is 0.00465).
    float radius = 0.0f;
    /// rect: its two edges from the corner `value`.
    glm::vec3 edge_u{0.0f}, edge_v{0.0f};

    /// A shape with an area, whose shadows are sampled.
    [[nodiscard]] bool is_area() const { return shape != LightShape::point; }
    /// Where a point light standing in for it would be: the sphere's or rectangle's centre, the
    /// sun's direction. Shading uses it (docs/design.md §9).
    [[nodiscard]] glm::vec3 center() const { return shape == LightShape::rect ? value + 0.5f * (edge_u + edge_v) : value; }
};

/// "point", "directional", "sphere", "rect" or "sun".
[[nodiscard]] const char* light_shape_name(const Light& light);

/// Axis-aligned bounds, world units.
struct Bounds {
    glm::vec3 lo{0.0f}, hi{0.0f};
    [[nodiscard]] glm::vec3 center() const { return 0.5f * (lo + hi); }
    [[nodiscard]] float diagonal() const;
};

/// The scene_radius for Camera::clip_from_world that keeps everything within `scene` between the
/// near and far planes of `camera`.
[[nodiscard]] float view_radius(const Camera& camera, const Bounds& scene);

/// A view of `focus` (the casters) from above and in front, its shadow in view.
[[nodiscard]] Camera frame_camera(const Bounds& focus, float aspect);

/// A point light above and to the side of `focus`.
[[nodiscard]] Light default_light(const Bounds& focus);

}  // namespace gridshadow
