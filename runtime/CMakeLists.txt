# gridshadow_format: the grid data model and the .gsg file. Shared by preprocess/ and the GL
# runtime; depends on GLM and fmt only (DESIGN §1: no CGAL below runtime/).
add_library(gridshadow_format STATIC
  atomic_file.cpp
  crc32.cpp
  grid.cpp
  grid_file.cpp
  grid_stats.cpp
  texture_layout.cpp
  cpu_traverse.cpp
)
target_include_directories(gridshadow_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridshadow_format PUBLIC glm::glm fmt::fmt PRIVATE gridshadow_warnings)

# gridshadow_gl: GL loader, context backends, shader programs, image/array output.
add_subdirectory(gl)
