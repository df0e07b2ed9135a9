#pragma once
// Test-only: a deliberately broken triangle-cell assignment (float separating-axis test, no
// margin) so the exactness check can be shown to fire. Never linked into shipped code.

#include "grid.hpp"

namespace gridshadow::test {

/// Float Akenine-Moller triangle/box overlap, no margin.
[[nodiscard]] bool float_triangle_box_overlap(const Triangle& t, glm::vec3 lo, glm::vec3 hi);

/// `reference` with every list rebuilt by the float test against the un-enlarged cell box.
[[nodiscard]] TwoLevelGrid rebuild_with_float_overlap(const SceneGeometry& scene,
                                                      const TwoLevelGrid& reference);

}  // namespace gridshadow::test
