# What every example needs: C++20, gridshadow (installed, or the tree it is built in), GLFW and
# stb from the system, the shared scene and GL helpers, and the repository's meshes.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT TARGET gridshadow::runtime)
  find_package(gridshadow 0.1 CONFIG REQUIRED COMPONENTS runtime preprocess)
endif()
find_package(glm CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EXAMPLE_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EXAMPLE_STB REQUIRED IMPORTED_TARGET stb)

function(gridshadow_example name)
  set(common ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  add_executable(${name} ${ARGN} ${common}/example_scene.cpp ${common}/gl_functions.cpp)
  target_include_directories(${name} PRIVATE ${common})
  target_link_libraries(${name} PRIVATE gridshadow::runtime gridshadow::preprocess glm::glm
                        PkgConfig::EXAMPLE_GLFW PkgConfig::EXAMPLE_STB)
  target_compile_definitions(${name} PRIVATE GRIDSHADOW_EXAMPLE_MESHES="${common}/../../meshes")
endfunction()
