#pragma once
// Colours of the overlays, defined once: the display shader gets them as uniforms and the HUD
// draws its legends from the same values.

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

namespace gridshadow::viewer {

/// Heatmap ramp from no cost to the scale's maximum: dark blue, blue, cyan, green, yellow, red,
/// white. Evenly spaced stops; perceptually ordered so that "more work" always reads brighter.
inline constexpr std::array<glm::vec3, 7> kHeatRamp{{
    {0.05f, 0.03f, 0.20f},
    {0.10f, 0.25f, 0.85f},
    {0.05f, 0.75f, 0.90f},
    {0.20f, 0.85f, 0.25f},
    {0.98f, 0.88f, 0.15f},
    {0.90f, 0.20f, 0.10f},
    {1.00f, 1.00f, 1.00f},
}};

/// The ramp at t in [0, 1] (clamped), linear between stops; the shader does the same.
[[nodiscard]] glm::vec3 heat_color(float t);

/// Shadow-mask colours by shadow code: lit, shadowed, facing away (shadowed by rule, not traced),
/// unfinished (a loop cap cut the walk and no resume pass finished it), and no geometry (255).
inline constexpr std::array<glm::vec3, 5> kMaskColors{{
    {0.95f, 0.95f, 0.95f},
    {0.02f, 0.02f, 0.02f},
    {0.35f, 0.20f, 0.55f},
    {0.10f, 0.90f, 0.20f},
    {0.16f, 0.18f, 0.22f},
}};
inline constexpr std::array<const char*, 5> kMaskLabels{
    {"lit (0)", "shadowed (1)", "facing away (2)", "unfinished (3)", "no geometry (255)"}};

/// Wireframe colours (RGBA): the coarse lattice, coarse cells that own a sub-grid, fine cells.
inline constexpr glm::vec3 kCoarseLineColor{0.85f, 0.85f, 0.85f};
inline constexpr float kCoarseLineAlpha = 0.30f;
inline constexpr glm::vec3 kSubgridBoxColor{1.00f, 0.80f, 0.15f};
inline constexpr float kSubgridBoxAlpha = 0.90f;
inline constexpr glm::vec3 kFineLineColor{0.20f, 0.90f, 1.00f};
inline constexpr float kFineLineAlpha = 0.22f;

}  // namespace gridshadow::viewer
