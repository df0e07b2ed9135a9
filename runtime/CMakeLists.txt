# The runtime's layers, each a folder and a static library, each depending only on the ones above
# it (docs/design.md §1); none uses CGAL or OpenMesh.
#   base    files, errors, checksums, .npy and PNG writers
#   format  the grid data model, the .gsg file, the view
#   trace   texture packing, the CPU mirror of the walk, focus box, loop cap
#   gl      GL loader, contexts, shader programs, framebuffers (gl/)
#   render  the grid in GL, the renderer, the segment tracer, the mask pass, the include
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRIDSHADOW_STB REQUIRED IMPORTED_TARGET stb)

# Public headers are <gridshadow/...> (include/); the library's own headers stay in the build tree.
add_library(gridshadow_base STATIC base/atomic_file.cpp base/crc32.cpp base/image_io.cpp base/npy.cpp)
target_include_directories(gridshadow_base
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/base>)
target_link_libraries(gridshadow_base PUBLIC glm::glm fmt::fmt PRIVATE PkgConfig::GRIDSHADOW_STB gridshadow_warnings)

add_library(gridshadow_format STATIC format/bvh.cpp format/grid.cpp format/grid_file.cpp format/grid_stats.cpp format/empty_reach.cpp format/list_clusters.cpp
  format/smooth_normals.cpp format/view.cpp)
target_include_directories(gridshadow_format PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/format>)
target_link_libraries(gridshadow_format PUBLIC gridshadow_base PRIVATE gridshadow_warnings)

add_library(gridshadow_trace STATIC trace/texture_layout.cpp trace/bvh_traverse.cpp trace/cpu_traverse.cpp trace/division_error.cpp
  trace/focus_box.cpp trace/light_samples.cpp trace/loop_cap.cpp trace/scene_packing.cpp trace/segment_box.cpp trace/shadow_grid.cpp trace/triangle_plane.cpp trace/surface_point.cpp)
target_include_directories(gridshadow_trace PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/trace>)
target_link_libraries(gridshadow_trace PUBLIC gridshadow_format PRIVATE gridshadow_warnings)

# gridshadow_gl: GL loader, context backends, shader programs, image/array output.
add_subdirectory(gl)

# gridshadow_runtime (the render layer): texture upload, the passes, the renderer, the segment
# tracer, the mask pass and the include; the shaders are embedded so the tools run from any
# directory (docs/design.md §6).
add_library(gridshadow_runtime STATIC render/gpu_grid.cpp render/prepass.cpp render/resume_passes.cpp
  render/scene_textures.cpp render/segment_tracer.cpp render/shadow_mask.cpp render/shadow_renderer.cpp
  render/walk_variant.cpp)
gridshadow_embed_files(gridshadow_runtime
  NAMESPACE gridshadow::shaders
  BASENAME embedded_shaders
  FILES
    ${PROJECT_SOURCE_DIR}/shaders/beam.glsl
    ${PROJECT_SOURCE_DIR}/shaders/box.glsl
    ${PROJECT_SOURCE_DIR}/shaders/bvh_traverse.glsl
    ${PROJECT_SOURCE_DIR}/shaders/fetch.glsl
    ${PROJECT_SOURCE_DIR}/shaders/fullscreen.vert
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.frag
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.vert
    ${PROJECT_SOURCE_DIR}/shaders/gridshadow_include.glsl
    ${PROJECT_SOURCE_DIR}/shaders/intersect.glsl
    ${PROJECT_SOURCE_DIR}/shaders/light_samples.glsl
    ${PROJECT_SOURCE_DIR}/shaders/mask_resolve.frag
    ${PROJECT_SOURCE_DIR}/shaders/offset.glsl
    ${PROJECT_SOURCE_DIR}/shaders/resume_mark.frag
    ${PROJECT_SOURCE_DIR}/shaders/segments.frag
    ${PROJECT_SOURCE_DIR}/shaders/subgrid.glsl
    ${PROJECT_SOURCE_DIR}/shaders/shade.frag
    ${PROJECT_SOURCE_DIR}/shaders/shadowmap.frag
    ${PROJECT_SOURCE_DIR}/shaders/shadowmap.vert
    ${PROJECT_SOURCE_DIR}/shaders/traverse.glsl
    ${PROJECT_SOURCE_DIR}/shaders/version.glsl
    ${PROJECT_SOURCE_DIR}/shaders/walk_counters.glsl
)
target_include_directories(gridshadow_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/render>)
target_link_libraries(gridshadow_runtime PUBLIC gridshadow_trace gridshadow_gl PRIVATE gridshadow_warnings)
add_library(gridshadow::runtime ALIAS gridshadow_runtime)
set_target_properties(gridshadow_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(gridshadow_format PROPERTIES EXPORT_NAME format)
set_target_properties(gridshadow_base PROPERTIES EXPORT_NAME base)
set_target_properties(gridshadow_trace PROPERTIES EXPORT_NAME trace)
