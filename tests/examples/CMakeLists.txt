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
set_tests_properties(example_embed_package PROPERTIES TIMEOUT 600 FIXTURES_SETUP installed_package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
# The comparison bites: the same mask against a frame lit from slightly elsewhere must fail.
add_test(NAME example_embed_compare_bites COMMAND sh -c
  "$<TARGET_FILE:gridshadow-render> ${work}/embed/scene.gsg -o ${work}/embed/moved.png --size 320x240 --light $(cat ${work}/embed/moved_light) --dump ${work}/embed/moved >/dev/null && $<TARGET_FILE:gridshadow_compare_shadow_mask> ${work}/embed/mask.png ${work}/embed/moved")
set_tests_properties(example_embed_compare_bites PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED installed_package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# The runtime component alone: configured with -DGRIDSHADOW_BUILD_PREPROCESS=OFF, built, installed,
# and used by a consumer that only loads a .gsg (no CGAL, OpenMesh or TBB anywhere).
add_test(NAME package_runtime_only COMMAND sh -c
  "set -e; rm -rf ${work}/runtime_only; \
   cmake -S ${PROJECT_SOURCE_DIR} -B ${work}/runtime_only/build -G '${CMAKE_GENERATOR}' -DCMAKE_BUILD_TYPE=Release \
     -DGRIDSHADOW_BUILD_PREPROCESS=OFF >${work}/runtime_only.log; \
   cmake --build ${work}/runtime_only/build >>${work}/runtime_only.log; \
   cmake --install ${work}/runtime_only/build --prefix ${work}/runtime_only/prefix >>${work}/runtime_only.log; \
   test ! -e ${work}/runtime_only/prefix/include/gridshadow/build.hpp; \
   cmake -S ${CMAKE_CURRENT_SOURCE_DIR}/runtime_consumer -B ${work}/runtime_only/consumer -G '${CMAKE_GENERATOR}' \
     -DCMAKE_PREFIX_PATH=${work}/runtime_only/prefix >>${work}/runtime_only.log; \
   cmake --build ${work}/runtime_only/consumer >>${work}/runtime_only.log; \
   $<TARGET_FILE:gridshadow-preprocess> ${PROJECT_SOURCE_DIR}/meshes/teapot.obj -o ${work}/runtime_only/teapot.gsg >/dev/null; \
   ${work}/runtime_only/consumer/runtime_consumer ${work}/runtime_only/teapot.gsg")
set_tests_properties(package_runtime_only PROPERTIES TIMEOUT 900 LABELS package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# An application with its own, unprefixed glad links and runs beside the installed gridshadow.
add_test(NAME package_own_glad COMMAND sh -c
  "set -e; rm -rf ${work}/own_glad; \
   cmake -S ${CMAKE_CURRENT_SOURCE_DIR}/own_glad -B ${work}/own_glad -G '${CMAKE_GENERATOR}' \
     -DCMAKE_PREFIX_PATH=${work}/embed/prefix >${work}/own_glad.log; \
   cmake --build ${work}/own_glad >>${work}/own_glad.log; \
   ${work}/own_glad/own_glad ${PROJECT_SOURCE_DIR}/meshes/cube.obj")
set_tests_properties(package_own_glad PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED installed_package LABELS package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# The same consumer with gridshadow's source tree inside it (add_subdirectory, runtime only).
add_test(NAME package_add_subdirectory COMMAND sh -c
  "set -e; rm -rf ${work}/add_subdirectory; \
   cmake -S ${CMAKE_CURRENT_SOURCE_DIR}/runtime_consumer -B ${work}/add_subdirectory -G '${CMAKE_GENERATOR}' \
     -DCMAKE_BUILD_TYPE=Release -DGRIDSHADOW_SOURCE=${PROJECT_SOURCE_DIR} >${work}/add_subdirectory.log; \
   cmake --build ${work}/add_subdirectory --target runtime_consumer >>${work}/add_subdirectory.log; \
   $<TARGET_FILE:gridshadow-preprocess> ${PROJECT_SOURCE_DIR}/meshes/cube.obj -o ${work}/add_subdirectory/cube.gsg >/dev/null; \
   ${work}/add_subdirectory/runtime_consumer ${work}/add_subdirectory/cube.gsg")
set_tests_properties(package_add_subdirectory PROPERTIES TIMEOUT 900 LABELS package
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
