# A consumer of the runtime component alone (an install built with -DGRIDSHADOW_BUILD_PREPROCESS=OFF):
# it loads a preprocessed .gsg and traces through the CPU walk and the GPU include.
cmake_minimum_required(VERSION 3.25)
project(gridshadow_runtime_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gridshadow 0.1 CONFIG REQUIRED COMPONENTS runtime)
if(gridshadow_preprocess_FOUND)
  message(FATAL_ERROR "a runtime-only install should not provide the preprocess component")
endif()
add_executable(runtime_consumer main.cpp)
target_link_libraries(runtime_consumer PRIVATE gridshadow::runtime)
