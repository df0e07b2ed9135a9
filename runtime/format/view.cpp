#include "view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace gridshadow {

float Bounds::diagonal() const { return glm::length(hi - lo); }

glm::mat4 Camera::clip_from_world(float aspect, float scene_radius) const {
    const float dist = glm::length(target - eye);
    const float far_plane = dist + 2.0f * scene_radius;
    const float near_plane = std::max(far_plane * 1e-4f, dist - 2.0f * scene_radius);
    return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane) *
           glm::lookAt(eye, target, up);
}

PixelRays Camera::pixel_rays(int width, int height) const {
    // glm::lookAt's basis and glm::perspective's half-extents: window x in [0, width] maps to
    // -tan(fov/2) * aspect ... +tan(fov/2) * aspect along `right`.
    const glm::vec3 forward = glm::normalize(target - eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, up));
    const glm::vec3 true_up = glm::cross(right, forward);
    const float half_y = std::tan(glm::radians(fov_y_degrees) * 0.5f);
    const float half_x = half_y * static_cast<float>(width) / static_cast<float>(height);
    PixelRays r;
    r.dx = right * (2.0f * half_x / static_cast<float>(width));
    r.dy = true_up * (2.0f * half_y / static_cast<float>(height));
    r.corner = forward - right * half_x - true_up * half_y;
    return r;
}

ViewRays view_rays(const glm::mat4& world_from_clip, int width, int height) {
    const glm::dmat4 m(world_from_clip);
    // The eye is the point clip space sees at w = 0 in the view direction: (0, 0, 1, 0).
    const glm::dvec4 eye_h = m * glm::dvec4(0.0, 0.0, 1.0, 0.0);
    const double scale = std::max({std::abs(eye_h.x), std::abs(eye_h.y), std::abs(eye_h.z)});
    if (!(std::abs(eye_h.w) > 1e-12 * scale))
        throw std::invalid_argument("the view has no eye point (an orthographic or singular projection)");
    const glm::dvec3 eye = glm::dvec3(eye_h) / eye_h.w;
    // Through window point (x, y) on the far plane; affine in (x, y) for a perspective view.
    auto dir = [&](double x, double y) {
        const glm::dvec4 f = m * glm::dvec4(2.0 * x / width - 1.0, 2.0 * y / height - 1.0, 1.0, 1.0);
        return glm::dvec3(f) / f.w - eye;
    };
    const glm::dvec3 d00 = dir(0.0, 0.0);
    ViewRays v;
    v.eye = glm::vec3(eye);
    v.rays.corner = glm::vec3(d00);
    v.rays.dx = glm::vec3(dir(1.0, 0.0) - d00);
    v.rays.dy = glm::vec3(dir(0.0, 1.0) - d00);
    return v;
}

float view_radius(const Camera& camera, const Bounds& scene) {
    return std::max(0.5f * scene.diagonal(), 1e-6f) + glm::length(camera.target - scene.center());
}

Camera frame_camera(const Bounds& focus, float aspect) {
    Camera c;
    const float radius = std::max(0.5f * focus.diagonal(), 1e-6f);
    // Aim a little past the centre, towards where the default light throws the shadow.
    c.target = focus.center() + glm::vec3(0.25f, -0.1f, -0.25f) * radius;
    const glm::vec3 from = glm::normalize(glm::vec3(0.45f, -1.0f, 0.75f));
    const float half = glm::radians(c.fov_y_degrees) * 0.5f;
    const float fit = std::min(std::tan(half), std::tan(half) * aspect);
    c.eye = c.target + from * (1.3f * radius / fit);
    return c;
}

Light default_light(const Bounds& focus) {
    const float r = 0.5f * focus.diagonal();
    return {false, focus.center() + glm::vec3(-1.2f, -0.5f, 2.4f) * r};
}

}  // namespace gridshadow

namespace gridshadow {

const char* light_shape_name(const Light& light) {
    switch (light.shape) {
        case LightShape::point: return light.directional ? "directional" : "point";
        case LightShape::sphere: return "sphere";
        case LightShape::rect: return "rect";
        case LightShape::sun: return "sun";
    }
    return "?";
}

}  // namespace gridshadow
