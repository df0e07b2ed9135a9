# A consumer of the runtime component alone (an install built with -DGRIDSHADOW_BUILD_PREPROCESS=OFF,
# or gridshadow's tree added with add_subdirectory):
# it loads a preprocessed .gsg and traces through the CPU walk and the GPU include.
cmake_minimum_required(VERSION 3.25)
project(gridshadow_runtime_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
# -DGRIDSHADOW_SOURCE=DIR: gridshadow's source tree inside this project (add_subdirectory) instead of
# an installed package; either way the same gridshadow:: targets.
if(DEFINED GRIDSHADOW_SOURCE)
  set(GRIDSHADOW_BUILD_PREPROCESS OFF CACHE BOOL "")
  add_subdirectory(${GRIDSHADOW_SOURCE} gridshadow)
else()
  find_package(gridshadow 0.1 CONFIG REQUIRED COMPONENTS runtime)
  if(gridshadow_preprocess_FOUND)
    message(FATAL_ERROR "a runtime-only install should not provide the preprocess component")
  endif()
endif()
add_executable(runtime_consumer main.cpp)
target_link_libraries(runtime_consumer PRIVATE gridshadow::runtime)
