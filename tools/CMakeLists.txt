find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

add_executable(gridshadow-preprocess gridshadow_preprocess.cpp)
target_link_libraries(gridshadow-preprocess PRIVATE gridshadow_preprocess CLI11::CLI11 gridshadow_warnings)

add_library(gridshadow_teapot STATIC teapot_tessellate.cpp)
target_include_directories(gridshadow_teapot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridshadow_teapot PUBLIC glm::glm fmt::fmt PRIVATE gridshadow_warnings)
add_executable(gridshadow-teapot teapot_mesh.cpp)
target_link_libraries(gridshadow-teapot PRIVATE gridshadow_teapot CLI11::CLI11 gridshadow_warnings)

# Shared by the render tool and the viewer: inputs to GridScenes, frame dumps.
add_library(gridshadow_tools STATIC cost_heatmap.cpp frame_dump.cpp render_inputs.cpp shadow_check.cpp soft_shadow_check.cpp)
target_include_directories(gridshadow_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(TBB CONFIG REQUIRED)
target_link_libraries(gridshadow_tools PUBLIC gridshadow_preprocess gridshadow_runtime PRIVATE TBB::tbb gridshadow_warnings)

add_executable(gridshadow-render gridshadow_render.cpp)
target_link_libraries(gridshadow-render PRIVATE gridshadow_tools CLI11::CLI11 gridshadow_warnings)

# glTF scenes the project makes itself (the bench's multi-object scenes, the tests' files).
add_library(gridshadow_gltf_writer STATIC gltf_writer.cpp)
target_include_directories(gridshadow_gltf_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridshadow_gltf_writer PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE fmt::fmt gridshadow_warnings)
add_executable(gridshadow-scenes scene_generator.cpp)
find_package(assimp CONFIG REQUIRED)
target_link_libraries(gridshadow-scenes PRIVATE gridshadow_gltf_writer gridshadow_preprocess assimp::assimp CLI11::CLI11 gridshadow_warnings)

add_executable(gridshadow-check gridshadow_check.cpp)
target_link_libraries(gridshadow-check PRIVATE gridshadow_tools CLI11::CLI11 gridshadow_warnings)

add_subdirectory(viewer)
add_subdirectory(bench)
