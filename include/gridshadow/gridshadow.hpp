#pragma once
/// \file
/// The whole public API of gridshadow: pixel-exact ray-traced shadows for an OpenGL renderer.
///
/// - <gridshadow/shadow_grid.hpp>: a preprocessed scene (load, save, the CPU reference walk).
/// - <gridshadow/build.hpp>: building one from triangles in memory or from a file (component
///   `preprocess`, where it was built: GRIDSHADOW_HAS_PREPROCESS).
/// - <gridshadow/gpu_grid.hpp>: the grid in the caller's GL context, the shader include.
/// - <gridshadow/shadow_mask.hpp>: the shadow-mask pass for deferred renderers.
/// - <gridshadow/shadow_renderer.hpp>, <gridshadow/render_settings.hpp>: gridshadow's own
///   offscreen frame (what its tools draw), for batch rendering and tests of coverage and holes.
/// - <gridshadow/view.hpp>: the tools' camera and light, and view rays from a caller's matrix.
/// - <gridshadow/gl_context.hpp>: offscreen or windowed contexts for callers that have none.
/// - <gridshadow/error.hpp>: InputError, TextureLimitError, ShaderBuildError.
///
/// docs/api.md walks through adding the shadows to an existing renderer.

#include <gridshadow/config.hpp>
#include <gridshadow/error.hpp>
#include <gridshadow/gl_context.hpp>
#include <gridshadow/gpu_grid.hpp>
#include <gridshadow/proc_address.hpp>
#include <gridshadow/shadow_grid.hpp>
#include <gridshadow/render_settings.hpp>
#include <gridshadow/shadow_mask.hpp>
#include <gridshadow/shadow_renderer.hpp>
#include <gridshadow/view.hpp>
#if GRIDSHADOW_HAS_PREPROCESS
#include <gridshadow/build.hpp>
#endif
