# The examples as a user builds them: each a separate CMake project against the installed package
# (cmake --install to a temporary prefix, configure, build, run offscreen), its shadow compared
# with gridshadow-render's frame of the same view.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRIDSHADOW_EXAMPLE_TEST_STB REQUIRED IMPORTED_TARGET stb)
add_executable(gridshadow_compare_shadow_mask compare_shadow_mask.cpp)
target_link_libraries(gridshadow_compare_shadow_mask PRIVATE gridshadow_tools PkgConfig::GRIDSHADOW_EXAMPLE_TEST_STB
                      gridshadow_warnings)
target_compile_definitions(gridshadow_compare_shadow_mask PRIVATE STB_IMAGE_IMPLEMENTATION STB_IMAGE_STATIC)

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME example_deferred_package COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/example_package.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} deferred ${work}/deferred $<TARGET_FILE:gridshadow-render>
  $<TARGET_FILE:gridshadow_compare_shadow_mask> ${CMAKE_GENERATOR})
set_tests_properties(example_deferred_package PROPERTIES TIMEOUT 600
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
add_test(NAME example_embed_package COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/example_package.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} embed ${work}/embed $<TARGET_FILE:gridshadow-render>
  $<TARGET_FILE:gridshadow_compare_shadow_mask> ${CMAKE_GENERATOR})
set_tests_properties(example_embed_package PROPERTIES TIMEOUT 600
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
# The comparison bites: the same mask against a frame lit from slightly elsewhere must fail.
add_test(NAME example_embed_compare_bites COMMAND sh -c
  "$<TARGET_FILE:gridshadow-render> ${work}/embed/scene.gsg -o ${work}/embed/moved.png --size 320x240 --light $(cat ${work}/embed/moved_light) --dump ${work}/embed/moved >/dev/null && $<TARGET_FILE:gridshadow_compare_shadow_mask> ${work}/embed/mask.png ${work}/embed/moved")
set_tests_properties(example_embed_compare_bites PROPERTIES WILL_FAIL TRUE DEPENDS example_embed_package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
