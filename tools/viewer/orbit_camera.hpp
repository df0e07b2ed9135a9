#pragma once
// A camera that orbits a target point (Z-up), as the mouse drives it, and a light moved the same
// way around the casters. Both keep spherical coordinates so that drags stay intuitive and the
// camera never flips over the pole.

#include <glm/vec3.hpp>

#include <gridshadow/view.hpp>

namespace gridshadow::viewer {

/// Unit vector at `azimuth_deg` around +Z from +X and `elevation_deg` above the XY plane.
[[nodiscard]] glm::vec3 spherical_direction(float azimuth_deg, float elevation_deg);

class OrbitCamera {
public:
    /// Takes position and target from `camera`; elevation is clamped to ±89°.
    void set(const Camera& camera);
    /// The default view of `focus` for an image of aspect width / height (frame_camera).
    void frame(const Bounds& focus, float aspect);

    /// Turns around the target, degrees.
    void orbit(float d_azimuth_deg, float d_elevation_deg);
    /// Moves towards the target by `steps` wheel notches (negative: away); never reaches it.
    void zoom(float steps);
    /// Moves target and eye so that the point under the cursor follows a drag of (dx, dy)
    /// pixels (y down) in a viewport `viewport_height` pixels tall.
    void pan(float dx_px, float dy_px, int viewport_height);

    [[nodiscard]] Camera camera() const;
    [[nodiscard]] float azimuth_deg() const { return azimuth_; }
    [[nodiscard]] float elevation_deg() const { return elevation_; }
    [[nodiscard]] float distance() const { return distance_; }

private:
    glm::vec3 target_{0.0f};
    float distance_ = 1.0f;   // world units, eye to target
    float azimuth_ = -65.0f;  // degrees
    float elevation_ = 35.0f;
    float fov_y_ = 40.0f;
};

/// A point light (or a sun) on a sphere around the casters' centre.
class LightRig {
public:
    /// The default light of `casters` (default_light): a point light above and to the side.
    void reset(const Bounds& casters);
    /// Takes over `light`, keeping the sphere centred on `center`.
    void set(const Light& light, glm::vec3 center);

    void orbit(float d_azimuth_deg, float d_elevation_deg);
    /// Multiplies the distance to the centre (point light only).
    void scale_distance(float factor);
    void set_directional(bool directional) { directional_ = directional; }
    /// Azimuth advanced by `degrees` (the scripted light path).
    void advance(float degrees) { orbit(degrees, 0.0f); }

    [[nodiscard]] Light light() const;
    /// The same light with a shape and size (ViewSettings::light_shape, light_size), relative to
    /// `diagonal` (the casters'): a sphere or a square facing the centre there, or the sun.
    [[nodiscard]] Light light(LightShape shape, float size, float diagonal) const;
    [[nodiscard]] bool directional() const { return directional_; }
    [[nodiscard]] float azimuth_deg() const { return azimuth_; }
    [[nodiscard]] float elevation_deg() const { return elevation_; }
    [[nodiscard]] float distance() const { return distance_; }

private:
    glm::vec3 center_{0.0f};
    float distance_ = 10.0f;
    float azimuth_ = 0.0f;
    float elevation_ = 60.0f;
    bool directional_ = false;
};

}  // namespace gridshadow::viewer
