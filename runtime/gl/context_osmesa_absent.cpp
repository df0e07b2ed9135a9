// The OSMesa backend of a build configured with -DGRIDSHADOW_OSMESA=OFF (a GPU machine's EGL-only
// build, tools/device/): asking for it is an error that says how to get it, never a crash.
#include <stdexcept>

#include "context_backends.hpp"

namespace gridshadow::detail {

std::unique_ptr<GlContext> create_osmesa_context(const ContextOptions&) {
    throw std::runtime_error(
        "OSMesa: this build has no OSMesa backend (configured with -DGRIDSHADOW_OSMESA=OFF); "
        "use --backend egl, or rebuild with -DGRIDSHADOW_OSMESA=ON");
}

}  // namespace gridshadow::detail
