# gridshadow_format: the grid data model and the .gsg file. Shared by preprocess/ and the GL
# runtime; depends on GLM and fmt only (docs/design.md §1: no CGAL below runtime/).
add_library(gridshadow_format STATIC
  atomic_file.cpp
  crc32.cpp
  grid.cpp
  grid_file.cpp
  grid_stats.cpp
  texture_layout.cpp
  cpu_traverse.cpp
  division_error.cpp
  empty_reach.cpp
  focus_box.cpp
  loop_cap.cpp
  scene_packing.cpp
  shadow_grid.cpp
  triangle_plane.cpp
  view.cpp
)
# Public headers are <gridshadow/...> (include/); the library's own headers stay in the build tree.
target_include_directories(gridshadow_format
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(gridshadow_format PUBLIC glm::glm fmt::fmt PRIVATE gridshadow_warnings)

# gridshadow_gl: GL loader, context backends, shader programs, image/array output.
add_subdirectory(gl)

# gridshadow_runtime: texture packing upload, the shadow renderer, camera and light. GL, GLM and
# fmt only; the shaders are embedded so the tools run from any directory (docs/design.md §6).
add_library(gridshadow_runtime STATIC
  gpu_grid.cpp
  prepass.cpp
  resume_passes.cpp
  scene_textures.cpp
  segment_tracer.cpp
  shadow_mask.cpp
  walk_variant.cpp
  shadow_renderer.cpp

)
gridshadow_embed_files(gridshadow_runtime
  NAMESPACE gridshadow::shaders
  BASENAME embedded_shaders
  FILES
    ${PROJECT_SOURCE_DIR}/shaders/fetch.glsl
    ${PROJECT_SOURCE_DIR}/shaders/fullscreen.vert
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.frag
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.vert
    ${PROJECT_SOURCE_DIR}/shaders/gridshadow_include.glsl
    ${PROJECT_SOURCE_DIR}/shaders/intersect.glsl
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
)
target_include_directories(gridshadow_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(gridshadow_runtime PUBLIC gridshadow_format gridshadow_gl PRIVATE gridshadow_warnings)
add_library(gridshadow::runtime ALIAS gridshadow_runtime)
set_target_properties(gridshadow_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(gridshadow_format PROPERTIES EXPORT_NAME format)
