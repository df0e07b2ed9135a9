#pragma once
// The focus box (docs/design.md §3 "skip what the scene does not need"): in a scene whose grid box
// is set by a few big casters — the teapot in a stadium, whose ground fills every coarse cell — the
// grid box holds the rays of nearly every pixel, so the pre-pass that answers rays missing it
// answers none. A segment that misses the box of every other caster can be blocked only by the big
// ones, and the pre-pass tests those few with the walk's own watertight test: the walk would have
// tested them in its cells (they are listed in every cell they touch) with the same result, and met
// nothing else (the box is the casters' bounds widened by 2 delta, and the shader adds delta more,
// as a sub-grid's box: docs/design.md §2 C2). So the pre-pass answers those rays exactly and the
// stencil keeps llvmpipe from running the tracing shader for them at all.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "grid.hpp"

namespace gridshadow {

/// The most big casters the pre-pass tests (each is a watertight test for every pixel there).
inline constexpr std::size_t kMaxBigCasters = 4;
/// A caster is big where its box spans at least this fraction of the grid box on two axes.
inline constexpr float kBigCasterSpan = 0.5f;
/// The focus box pays where its volume is at most this fraction of the grid box's.
inline constexpr double kFocusVolumeFraction = 0.25;

struct FocusBox {
    std::vector<uint32_t> big;  ///< ids of the big casters, ascending (1..kMaxBigCasters)
    /// Bounds of every other caster widened by 2 delta, world units; where there is none, one
    /// point outside the grid box.
    glm::vec3 lo{0.0f};
    glm::vec3 hi{0.0f};
};

/// The focus box of `gs` where it pays: a grid of more than one cell, 1 to kMaxBigCasters big
/// casters and every other caster inside a box of at most kFocusVolumeFraction of the grid box.
/// Empty otherwise.
[[nodiscard]] std::optional<FocusBox> find_focus_box(const GridScene& gs);

/// The shader's constants for `focus` (none without one), every float as its bits. How many big
/// casters the pre-pass tests, GS_FOCUS_BIG, is the walk variant's (walk_variant.hpp).
[[nodiscard]] std::string focus_defines(const std::optional<FocusBox>& focus, const SceneGeometry& scene);

}  // namespace gridshadow
