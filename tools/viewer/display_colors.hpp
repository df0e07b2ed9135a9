#pragma once
// Colours of the overlays, defined once: the display shader gets them as uniforms and the HUD
// draws its legends from the same values (the heat ramp: cost_heatmap.hpp, shared with
// gridshadow-render --heatmap).

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

namespace gridshadow::viewer {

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
