# gridshadow-deferred: gridshadow's shadow-mask pass in an application's own deferred renderer.
# Builds against an installed gridshadow (find_package) or inside gridshadow's own tree.
cmake_minimum_required(VERSION 3.25)
project(gridshadow_deferred LANGUAGES CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/../common/example.cmake)
gridshadow_example(gridshadow-deferred main.cpp)
