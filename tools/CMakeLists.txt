find_package(CLI11 CONFIG REQUIRED)

add_executable(gridshadow-preprocess gridshadow_preprocess.cpp)
target_link_libraries(gridshadow-preprocess PRIVATE gridshadow_preprocess CLI11::CLI11 gridshadow_warnings)

add_library(gridshadow_teapot STATIC teapot_tessellate.cpp)
target_include_directories(gridshadow_teapot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridshadow_teapot PUBLIC glm::glm fmt::fmt PRIVATE gridshadow_warnings)
add_executable(gridshadow-teapot teapot_mesh.cpp)
target_link_libraries(gridshadow-teapot PRIVATE gridshadow_teapot CLI11::CLI11 gridshadow_warnings)

# Shared by the render tool and the viewer: inputs to GridScenes, frame dumps.
add_library(gridshadow_tools STATIC cost_heatmap.cpp frame_dump.cpp render_inputs.cpp shadow_check.cpp)
target_include_directories(gridshadow_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(TBB CONFIG REQUIRED)
target_link_libraries(gridshadow_tools PUBLIC gridshadow_preprocess gridshadow_runtime PRIVATE TBB::tbb gridshadow_warnings)

add_executable(gridshadow-render gridshadow_render.cpp)
target_link_libraries(gridshadow-render PRIVATE gridshadow_tools CLI11::CLI11 gridshadow_warnings)

add_executable(gridshadow-check gridshadow_check.cpp)
target_link_libraries(gridshadow-check PRIVATE gridshadow_tools CLI11::CLI11 gridshadow_warnings)

add_subdirectory(viewer)
add_subdirectory(bench)
