# gridshadow-view: scripted runs under Xvfb, judged from their screenshots by a small C++
# checker (stb_image), plus the no-display message and the idle CPU use of render on demand.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRIDSHADOW_VIEW_TEST_STB REQUIRED IMPORTED_TARGET stb)
add_executable(gridshadow_check_screenshot check_screenshot.cpp)
target_link_libraries(gridshadow_check_screenshot PRIVATE PkgConfig::GRIDSHADOW_VIEW_TEST_STB gridshadow_warnings)

set(viewer_env "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache" "LP_NUM_THREADS=2")
set(src ${CMAKE_CURRENT_SOURCE_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/viewer_work)
set(check $<TARGET_FILE:gridshadow_check_screenshot>)

add_test(NAME viewer_no_display COMMAND sh ${src}/no_display.sh $<TARGET_FILE:gridshadow-view>)
set_tests_properties(viewer_no_display PROPERTIES ENVIRONMENT "${viewer_env}" LABELS viewer)

find_program(GRIDSHADOW_XVFB_RUN xvfb-run DOC "xvfb-run (Debian package xvfb), for the viewer tests")
if(NOT GRIDSHADOW_XVFB_RUN)
  message(STATUS "xvfb-run not found: the gridshadow-view screenshot tests are not registered")
  return()
endif()

# xvfb-run -a picks a free display number, racily: one Xvfb test at a time.
add_test(NAME viewer_screenshots
  COMMAND sh ${src}/make_screenshots.sh $<TARGET_FILE:gridshadow-view> $<TARGET_FILE:gridshadow-render>
          ${PROJECT_SOURCE_DIR} ${work})
set_tests_properties(viewer_screenshots PROPERTIES
  FIXTURES_SETUP viewer_images RESOURCE_LOCK xvfb ENVIRONMENT "${viewer_env}" TIMEOUT 300 LABELS viewer)

# name, WILL_FAIL, checker arguments
function(gridshadow_viewer_check name will_fail)
  add_test(NAME ${name} COMMAND ${check} ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED viewer_images WILL_FAIL ${will_fail} LABELS viewer)
endfunction()
gridshadow_viewer_check(viewer_shadow_visible OFF shadow ${work}/hud.png)
gridshadow_viewer_check(viewer_hud_drawn OFF hud ${work}/hud.png)
# The checks must be able to fail: no HUD with --no-hud, no shadow when nothing casts.
gridshadow_viewer_check(viewer_hud_check_fails_without_hud ON hud ${work}/nohud.png)
gridshadow_viewer_check(viewer_shadow_check_fails_without_casters ON shadow ${work}/no_casters.png)
# The window shows the renderer's image pixel for pixel: it matches gridshadow-render's PNG.
gridshadow_viewer_check(viewer_matches_render OFF match ${work}/nohud.png ${work}/render.png)
gridshadow_viewer_check(viewer_match_check_fails_with_hud ON match ${work}/hud.png ${work}/render.png)
# Exact methods give the same picture in the viewer too; the overlays and the scripted camera
# and light path change it.
gridshadow_viewer_check(viewer_uniform_matches OFF match ${work}/uniform.png ${work}/nohud.png)
gridshadow_viewer_check(viewer_brute_matches OFF match ${work}/brute_small.png ${work}/render_small.png)
gridshadow_viewer_check(viewer_bvh_matches OFF match ${work}/bvh.png ${work}/nohud.png)
gridshadow_viewer_check(viewer_shadowmap_shadow OFF shadow ${work}/shadowmap.png)
gridshadow_viewer_check(viewer_half_resolution_shadow OFF shadow ${work}/half.png)
gridshadow_viewer_check(viewer_grid_overlay_drawn OFF differ ${work}/grid.png ${work}/nohud.png)
gridshadow_viewer_check(viewer_cost_heatmap_drawn OFF differ ${work}/cost.png ${work}/nohud.png)
gridshadow_viewer_check(viewer_shadow_mask_drawn OFF differ ${work}/mask.png ${work}/nohud.png)
gridshadow_viewer_check(viewer_orbit_moves OFF differ ${work}/orbit.png ${work}/nohud.png)
# A shader edit that does not compile: the error (file:line) is reported, the viewer keeps its
# working renderer and exits normally.
gridshadow_viewer_check(viewer_reload_error_keeps_image OFF shadow ${work}/reload_error.png)
add_test(NAME viewer_reload_error_reported
  COMMAND grep -E "shade\\.frag:[0-9]+:[0-9]+: error: .*no_such_variable" ${work}/reload_error.err)
set_tests_properties(viewer_reload_error_reported PROPERTIES FIXTURES_REQUIRED viewer_images LABELS viewer)
# An area light (a sphere, radius 15 % of the diagonal): its image accumulates over still frames
# (6 of 4 samples), a soft shadow unlike
# the point light's.
gridshadow_viewer_check(viewer_soft_shadow OFF shadow ${work}/soft.png)
gridshadow_viewer_check(viewer_soft_differs_from_hard OFF differ ${work}/soft.png ${work}/nohud.png)
add_test(NAME viewer_soft_accumulates
  COMMAND grep -E "\"accumulated_samples\": 24," ${work}/soft.json)
set_tests_properties(viewer_soft_accumulates PROPERTIES FIXTURES_REQUIRED viewer_images LABELS viewer)
add_test(NAME viewer_scripted_json
  COMMAND grep -E "\"fps\": [0-9.]+" ${work}/hud.json)
set_tests_properties(viewer_scripted_json PROPERTIES FIXTURES_REQUIRED viewer_images LABELS viewer)

add_test(NAME viewer_idle_cpu COMMAND sh ${src}/idle_cpu.sh $<TARGET_FILE:gridshadow-view> 3)
set_tests_properties(viewer_idle_cpu PROPERTIES RESOURCE_LOCK xvfb ENVIRONMENT "${viewer_env}" TIMEOUT 300 LABELS viewer)
