# gridshadow_preprocess: mesh loading, scenes and the exact grid builder (CGAL, OpenMesh, assimp,
# TBB).
find_package(CGAL CONFIG REQUIRED)
# CONFIG: CGAL's FindOpenMesh.cmake is broken (docs/design.md §8).
find_package(OpenMesh CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
# Scene formats (glTF 2.0, FBX, COLLADA, ...): scene_import.cpp alone uses it.
find_package(assimp CONFIG REQUIRED)
# The BVH peer's SAH builder (rtcBuildBVH): bvh_build.cpp alone uses it.
find_package(embree 3 CONFIG REQUIRED)

add_library(gridshadow_preprocess STATIC
  build_stats.cpp
  bvh_build.cpp
  degenerate.cpp
  exact_shadow.cpp
  gltf_scan.cpp
  grid_builder.cpp
  mesh_loader.cpp
  memory_limit.cpp
  mesh_scan.cpp
  refinement_step.cpp
  scene.cpp
  scene_import.cpp
  shadow_grid_build.cpp
  voxelize.cpp
)
target_include_directories(gridshadow_preprocess PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(gridshadow_preprocess
  PUBLIC gridshadow_trace nlohmann_json::nlohmann_json
  PRIVATE gridshadow_warnings CGAL::CGAL OpenMeshCore TBB::tbb assimp::assimp embree)
add_library(gridshadow::preprocess ALIAS gridshadow_preprocess)
set_target_properties(gridshadow_preprocess PROPERTIES EXPORT_NAME preprocess)
