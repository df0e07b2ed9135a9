#pragma once
// The second CPU anchor: our own grid walked on the CPU by the traversal's CPU mirror, on the same
// rays and threads as Embree, so the GPU pass through llvmpipe can be set against the same
// algorithm as plain scalar code on the same cores. The mirror repeats the shader's arithmetic
// for the tests' sake and is not tuned for speed, so it bounds what a grid on the CPU could do
// from below, not from above.

#include <cstdint>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::bench {

/// Traces `rays` through `gs` with trace_shadow_ray_cpu (the shader's algorithm and float
/// expressions) on all threads (TBB, the same partition as EmbreeAnchor::trace); 1 per blocked
/// ray, in input order. `seconds` receives the wall-clock time of the trace.
[[nodiscard]] std::vector<uint8_t> trace_with_cpu_mirror(const GridScene& gs, const std::vector<ShadowRay>& rays,
                                                         double& seconds);

}  // namespace gridshadow::bench
