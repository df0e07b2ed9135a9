#pragma once
// The tools' light options (gridshadow-render, gridshadow-view): a point light, the sun, or an
// area light (sphere, rectangle, the sun with an angular radius), parsed with the tools' error
// convention (cli_error.hpp).

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <glm/trigonometric.hpp>

#include <gridshadow/view.hpp>

#include "cli_parse.hpp"

namespace gridshadow {

struct LightFlags {
    std::string point, sphere, rect, sun;
    float sun_angle_degrees = 0.0f;
};

inline void add_light_options(CLI::App& app, LightFlags& f) {
    app.add_option("--light", f.point, "Point light position x,y,z (default: above and to the side)");
    app.add_option("--light-sphere", f.sphere, "Sphere light x,y,z,r: centre and radius (soft shadows, --samples)");
    app.add_option("--light-rect", f.rect,
                   "Rectangle light x,y,z,ux,uy,uz,vx,vy,vz: a corner and its two edges (soft shadows, --samples)");
    app.add_option("--sun", f.sun, "Directional light: direction towards the light dx,dy,dz");
    app.add_option("--sun-angle", f.sun_angle_degrees,
                   "--sun: the sun's angular radius in degrees (soft shadows, --samples; the real sun's is 0.27)");
}

/// `count` finite comma-separated numbers; otherwise InputError "OPTION: 'TEXT' is not FORM".
[[nodiscard]] inline std::vector<float> parse_floats(const std::string& s, const char* option, std::size_t count,
                                                     const char* form) {
    std::vector<float> v;
    std::istringstream in(s);
    for (std::size_t i = 0; i < count; ++i) {
        float x = 0.0f;
        char comma = ',';
        if ((i > 0 && (!(in >> comma) || comma != ',')) || !(in >> x) || !std::isfinite(x))
            throw InputError(fmt::format("{}: '{}' is not {}", option, s, form));
        v.push_back(x);
    }
    if (!in.eof() && in.peek() != std::char_traits<char>::eof())
        throw InputError(fmt::format("{}: '{}' is not {}", option, s, form));
    return v;
}

/// The light the flags give, or nothing where none is given. InputError where two are given or
/// one is not a light (a zero radius or direction, parallel edges).
[[nodiscard]] inline std::optional<Light> light_from_flags(const LightFlags& f) {
    const int given = !f.point.empty() + !f.sphere.empty() + !f.rect.empty() + !f.sun.empty();
    if (given > 1) throw InputError("--light, --light-sphere, --light-rect and --sun: give one light, not several");
    if (f.sun_angle_degrees != 0.0f && f.sun.empty()) throw InputError("--sun-angle: needs --sun");
    std::optional<Light> l;
    if (!f.point.empty()) l = Light{false, parse_vec3(f.point, "--light")};
    if (!f.sphere.empty()) {
        const std::vector<float> v = parse_floats(f.sphere, "--light-sphere", 4, "x,y,z,r");
        l = Light{false, {v[0], v[1], v[2]}, LightShape::sphere, v[3]};
        if (!(v[3] > 0.0f)) throw InputError(fmt::format("--light-sphere: the radius {} is not positive", v[3]));
    }
    if (!f.rect.empty()) {
        const std::vector<float> v = parse_floats(f.rect, "--light-rect", 9, "x,y,z,ux,uy,uz,vx,vy,vz");
        l = Light{false, {v[0], v[1], v[2]}, LightShape::rect, 0.0f, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}};
        if (glm::length(glm::cross(l->edge_u, l->edge_v)) == 0.0f)
            throw InputError("--light-rect: the edges are parallel or zero (the rectangle has no area)");
    }
    if (!f.sun.empty()) {
        l = Light{true, parse_vec3(f.sun, "--sun")};
        if (l->value == glm::vec3(0.0f)) throw InputError("--sun: the direction is zero");
        if (f.sun_angle_degrees != 0.0f) {
            if (!(f.sun_angle_degrees > 0.0f && f.sun_angle_degrees <= 45.0f))
                throw InputError(fmt::format("--sun-angle: {} is outside (0, 45] degrees", f.sun_angle_degrees));
            l->shape = LightShape::sun;
            l->radius = glm::radians(f.sun_angle_degrees);
        }
    }
    return l;
}

}  // namespace gridshadow
