# gridshadow-embed: gridshadow's shadows in an application's own renderer. Builds against an
# installed gridshadow (find_package) or inside gridshadow's own tree (add_subdirectory).
cmake_minimum_required(VERSION 3.25)
project(gridshadow_embed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(NOT TARGET gridshadow::runtime)
  find_package(gridshadow 0.1 CONFIG REQUIRED COMPONENTS runtime preprocess)
endif()
find_package(glm CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EMBED_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EMBED_STB REQUIRED IMPORTED_TARGET stb)

add_executable(gridshadow-embed main.cpp gl_functions.cpp)
target_link_libraries(gridshadow-embed PRIVATE gridshadow::runtime gridshadow::preprocess glm::glm
                      PkgConfig::EMBED_GLFW PkgConfig::EMBED_STB)
# The meshes it draws by default: the repository's.
target_compile_definitions(gridshadow-embed PRIVATE
  GRIDSHADOW_EMBED_MESHES="${CMAKE_CURRENT_SOURCE_DIR}/../../meshes")
