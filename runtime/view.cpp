#include "view.hpp"

#include <algorithm>
#include <cmath>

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
