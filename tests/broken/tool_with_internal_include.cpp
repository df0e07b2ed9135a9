// A tool that reaches past the public API: tools_use_public_api.sh must refuse it.
#include <gridshadow/shadow_renderer.hpp>

#include "scene_packing.hpp"
