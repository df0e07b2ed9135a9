# gridshadow-embed: gridshadow's shadows in an application's own forward renderer (the shader
# include). Builds against an installed gridshadow (find_package) or inside gridshadow's own tree
# (add_subdirectory).
cmake_minimum_required(VERSION 3.25)
project(gridshadow_embed LANGUAGES CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake)
gridshadow_example(gridshadow-embed main.cpp)
