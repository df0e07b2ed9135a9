#include "cpu_mirror_anchor.hpp"

#include <chrono>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "focus_box.hpp"

namespace gridshadow::bench {

std::vector<uint8_t> trace_with_cpu_mirror(const GridScene& gs, const std::vector<ShadowRay>& rays, double& seconds) {
    std::vector<uint8_t> blocked(rays.size(), 0);
    // The work the GPU passes do: the pre-pass's focus test where the scene has a focus box.
    const std::optional<FocusBox> focus = find_focus_box(gs);
    TraceSwitches sw;
    sw.focus = focus ? &*focus : nullptr;
    const auto a = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) blocked[i] = trace_shadow_ray_cpu(gs, rays[i], sw) ? 1 : 0;
    });
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    return blocked;
}

}  // namespace gridshadow::bench
