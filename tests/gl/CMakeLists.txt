# GL tests: OSMesa image tests (run everywhere), EGL where a display is found, GLFW's
# no-display error. Built only with the rest of the tests (top level, GRIDSHADOW_BUILD_TESTS).
add_executable(gridshadow_gl_tests
  gl_test_context.cpp
  test_framebuffer.cpp
  test_gl_context.cpp
  test_output_files.cpp
  test_shader_program.cpp
)
target_link_libraries(gridshadow_gl_tests PRIVATE
  gridshadow_gl gridshadow_gl_test_shaders GTest::gtest_main gridshadow_warnings)

include(GoogleTest)
# Mesa would otherwise fill ~/.cache/mesa_shader_cache; two llvmpipe threads match the shared
# two-core machines. Each property holds one value: gtest_discover_tests splits list-valued
# properties on ';' (escapes do not survive), so the second variable goes through
# ENVIRONMENT_MODIFICATION.
gtest_discover_tests(gridshadow_gl_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES
    ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesa_shader_cache"
    ENVIRONMENT_MODIFICATION "LP_NUM_THREADS=set:2"
    LABELS gl)
