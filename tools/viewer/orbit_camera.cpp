#include "orbit_camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace gridshadow::viewer {
namespace {

// Short of the pole: lookAt with a Z-up vector degenerates when looking straight down.
constexpr float kMaxElevation = 89.0f;

float wrap_degrees(float a) { return std::remainder(a, 360.0f); }

// Azimuth, elevation (degrees) and length of `v`.
void to_spherical(glm::vec3 v, float& azimuth, float& elevation, float& length) {
    length = glm::length(v);
    if (length <= 0.0f) {
        azimuth = 0.0f;
        elevation = 0.0f;
        return;
    }
    azimuth = glm::degrees(std::atan2(v.y, v.x));
    elevation = glm::degrees(std::asin(std::clamp(v.z / length, -1.0f, 1.0f)));
}

}  // namespace

glm::vec3 spherical_direction(float azimuth_deg, float elevation_deg) {
    const float az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
    return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

void OrbitCamera::set(const Camera& camera) {
    target_ = camera.target;
    fov_y_ = camera.fov_y_degrees;
    to_spherical(camera.eye - camera.target, azimuth_, elevation_, distance_);
    distance_ = std::max(distance_, 1e-6f);
    elevation_ = std::clamp(elevation_, -kMaxElevation, kMaxElevation);
}

void OrbitCamera::frame(const Bounds& focus, float aspect) { set(frame_camera(focus, aspect)); }

void OrbitCamera::orbit(float d_azimuth_deg, float d_elevation_deg) {
    azimuth_ = wrap_degrees(azimuth_ + d_azimuth_deg);
    elevation_ = std::clamp(elevation_ + d_elevation_deg, -kMaxElevation, kMaxElevation);
}

void OrbitCamera::zoom(float steps) {
    // Geometric steps: the same notch feels the same at any distance.
    distance_ = std::max(distance_ * std::pow(0.88f, steps), 1e-6f);
}

void OrbitCamera::pan(float dx_px, float dy_px, int viewport_height) {
    const Camera c = camera();
    const glm::vec3 forward = glm::normalize(c.target - c.eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
    const glm::vec3 up = glm::cross(right, forward);
    // World units per pixel in the plane of the target.
    const float per_px = 2.0f * distance_ * std::tan(glm::radians(fov_y_) * 0.5f) /
                         static_cast<float>(std::max(viewport_height, 1));
    target_ += (-dx_px * right + dy_px * up) * per_px;
}

Camera OrbitCamera::camera() const {
    Camera c;
    c.target = target_;
    c.eye = target_ + distance_ * spherical_direction(azimuth_, elevation_);
    c.up = {0.0f, 0.0f, 1.0f};
    c.fov_y_degrees = fov_y_;
    return c;
}

void LightRig::reset(const Bounds& casters) { set(default_light(casters), casters.center()); }

void LightRig::set(const Light& light, glm::vec3 center) {
    center_ = center;
    directional_ = light.directional;
    float length = 0.0f;
    if (light.directional) {
        to_spherical(light.value, azimuth_, elevation_, length);
    } else {
        to_spherical(light.value - center, azimuth_, elevation_, distance_);
        distance_ = std::max(distance_, 1e-6f);
    }
    elevation_ = std::clamp(elevation_, -kMaxElevation, kMaxElevation);
}

void LightRig::orbit(float d_azimuth_deg, float d_elevation_deg) {
    azimuth_ = wrap_degrees(azimuth_ + d_azimuth_deg);
    elevation_ = std::clamp(elevation_ + d_elevation_deg, -kMaxElevation, kMaxElevation);
}

void LightRig::scale_distance(float factor) { distance_ = std::max(distance_ * factor, 1e-6f); }

Light LightRig::light() const {
    const glm::vec3 d = spherical_direction(azimuth_, elevation_);
    if (directional_) return {true, d};
    return {false, center_ + distance_ * d};
}

Light LightRig::light(LightShape shape, float size, float diagonal) const {
    Light l = light();
    if (shape == LightShape::point) return l;
    if (directional_) {
        l.shape = LightShape::sun;
        l.radius = std::clamp(size, 1e-4f, 0.7f);
        return l;
    }
    const float r = std::max(size * diagonal, 1e-6f);
    if (shape == LightShape::sphere) {
        l.shape = LightShape::sphere;
        l.radius = r;
        return l;
    }
    // A square of half side r, facing the centre.
    const glm::vec3 to_center = glm::normalize(center_ - l.value);
    const glm::vec3 helper = std::abs(to_center.z) > 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    const glm::vec3 u = glm::normalize(glm::cross(to_center, helper)), v = glm::cross(to_center, u);
    l.shape = LightShape::rect;
    l.edge_u = 2.0f * r * u;
    l.edge_v = 2.0f * r * v;
    l.value -= r * (u + v);
    return l;
}

}  // namespace gridshadow::viewer
