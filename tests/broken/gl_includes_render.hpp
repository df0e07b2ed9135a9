// A GL-layer header that reaches up into the render layer: layering.sh must refuse it.
#include <gridshadow/gpu_grid.hpp>

#include "scene_textures.hpp"
