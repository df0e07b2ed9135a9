find_package(CLI11 CONFIG REQUIRED)

add_executable(gridshadow-preprocess gridshadow_preprocess.cpp)
target_link_libraries(gridshadow-preprocess PRIVATE gridshadow_preprocess CLI11::CLI11 gridshadow_warnings)

add_executable(gridshadow-teapot teapot_mesh.cpp)
target_link_libraries(gridshadow-teapot PRIVATE glm::glm fmt::fmt CLI11::CLI11 gridshadow_warnings)
