find_package(GTest CONFIG REQUIRED)

# One unit-test binary keeps link time low; CGAL stays in the library's few translation units.
add_executable(gridshadow_unit_tests
  test_bench_report.cpp
  test_cpu_traverse.cpp
  test_surface_point.cpp
  test_focus_box.cpp
  test_grid_builder.cpp
  test_grid_file.cpp
  test_light_samples.cpp
  test_list_clusters.cpp
  test_mesh_loader.cpp
  test_refinement_step.cpp
  test_scene.cpp
  test_scene_import.cpp
  test_simd_model.cpp
  test_smooth_normals.cpp
  test_texture_layout.cpp
  test_triangle_plane.cpp
  test_voxelize.cpp
  broken_overlap.cpp
  grid_reference.cpp
)
find_package(TBB CONFIG REQUIRED)
target_link_libraries(gridshadow_unit_tests PRIVATE gridshadow_preprocess gridshadow_gltf_writer gridshadow_bench_report TBB::tbb GTest::gtest_main gridshadow_warnings)
target_compile_definitions(gridshadow_unit_tests PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(gridshadow_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_subdirectory(gl)

# OSMesa image tests of the runtime (CPU-only, llvmpipe).
add_executable(gridshadow_render_tests test_render.cpp test_bvh.cpp test_view.cpp test_cost_heatmap.cpp test_public_api.cpp test_shadow_mask.cpp
  grid_reference.cpp
  verification_scenes.cpp)
target_link_libraries(gridshadow_render_tests PRIVATE gridshadow_gltf_writer gridshadow_tools GTest::gtest_main gridshadow_warnings)
target_compile_definitions(gridshadow_render_tests PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gridshadow_render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# Command-line interfaces (exit codes, messages, JSON keys, no partial outputs).
add_test(NAME cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh
  $<TARGET_FILE_DIR:gridshadow-preprocess> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# Exact verification of rendered shadows (OSMesa + CGAL reference), stress and broken variants.
add_executable(gridshadow_verify_tests test_verification.cpp test_forward_pass.cpp verification_scenes.cpp)
target_link_libraries(gridshadow_verify_tests PRIVATE gridshadow_tools GTest::gtest_main gridshadow_warnings)
target_compile_definitions(gridshadow_verify_tests PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gridshadow_verify_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache" TIMEOUT 600)

# Soft shadows: the sample sequence, every sample exact, convergence, broken variants.
add_executable(gridshadow_soft_tests test_soft_shadows.cpp verification_scenes.cpp)
target_link_libraries(gridshadow_soft_tests PRIVATE gridshadow_tools GTest::gtest_main gridshadow_warnings)
target_compile_definitions(gridshadow_soft_tests PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gridshadow_soft_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache" TIMEOUT 600)

# The examples built against the installed package, their shadows against gridshadow-render's.
add_subdirectory(examples)

# gridshadow-view under Xvfb (screenshots judged by a C++ checker), no-display message, idle CPU.
add_subdirectory(viewer)

# Benchmarks as smoke tests, so they never rot (seconds; the published numbers come from full runs).
if(TARGET gridshadow-bench)
  # The Pareto front's data, whose last row (the teapot's least wrong) is exact; the Embree rays
  # answered alike by the GPU pass, Embree and the grid's CPU mirror; and, where
  # gnuplot is installed (tools/install_deps.sh brings it), the plots.
  find_program(GNUPLOT_EXECUTABLE gnuplot)
  set(bench_smoke_plots "")
  if(GNUPLOT_EXECUTABLE)
    set(bench_smoke_plots " && test -s bench_smoke/pareto.png && test -s bench_smoke/budget.png && test -s bench_smoke/scaling.png")
  endif()
  add_test(NAME bench_smoke COMMAND sh -c
    "rm -rf bench_smoke && '$<TARGET_FILE:gridshadow-bench>' --quick --scenes teapot --out bench_smoke && grep -q '^teapot,' bench_smoke/pareto_front.csv && tail -n 1 bench_smoke/pareto_front.csv | grep -q ',0.00000$' && grep -q '\"cpu_mirror_answers_differ\": 0,' bench_smoke/results.json && ! grep -Eq '\"(cpu_mirror_)?answers_differ\": [1-9]' bench_smoke/results.json${bench_smoke_plots}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench_smoke PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache" TIMEOUT 300)
  # Rows as JSON lines while the bench runs, and --scene-seconds trimming the sweeps: with a
  # budget of ~0 every optional row is trimmed and counted, the budget-32 row is still measured
  # (what a GPU call cut short keeps: tools/device/gpu_bench.sh).
  add_test(NAME bench_rows_smoke COMMAND sh -c
    "rm -rf bench_rows && '$<TARGET_FILE:gridshadow-bench>' --quick --scenes teapot --methods twolevel,uniform --no-embree --scene-seconds 1e-9 --out bench_rows && head -n 1 bench_rows/rows.jsonl | grep -q '\"kind\":\"machine\"' && grep -q '\"kind\":\"run\".*\"param\":\"32\"' bench_rows/rows.jsonl && ! grep -q '\"param\":\"8\"' bench_rows/rows.jsonl && grep -q '\"kind\":\"trimmed\".*\"rows\":3' bench_rows/rows.jsonl"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench_rows_smoke PROPERTIES ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache" TIMEOUT 300)
  # The bench through EGL at a frame that is not square (what tools/device/gpu_bench.sh runs on a
  # GPU): the context is EGL's, every frame read back has 96x64 pixels, the check still finds
  # twolevel exact in every row. Skips (77) only where this machine's EGL gives no context (the
  # probe fails creating it); any later failure fails.
  add_test(NAME bench_smoke_egl COMMAND sh -c
    "if ! '$<TARGET_FILE:gridshadow-render>' '${PROJECT_SOURCE_DIR}/meshes/cube.obj' --backend egl --size 16x16 -o egl_probe.png >/dev/null 2>egl_probe.err; then grep -q '^error: egl: ' egl_probe.err && exit 77; cat egl_probe.err; exit 1; fi; rm -rf bench_egl && '$<TARGET_FILE:gridshadow-bench>' --quick --backend egl --scenes teapot --methods twolevel,uniform --no-embree --size 96 --height 64 --out bench_egl && grep -q '\"backend\": \"egl\"' bench_egl/results.json && grep -q '\"renderer\": \".*EGL' bench_egl/results.json && grep -q '\"height\": 64,' bench_egl/results.json && grep -q '\"pixels\": 6144,' bench_egl/results.json && ! grep '\"pixels\":' bench_egl/results.json | grep -qv '\"pixels\": 6144,' && grep -q 'frames 96x64' bench_egl/summary.md && tail -n 1 bench_egl/pareto_front.csv | grep -q '^teapot,[a-z]*,.*,0.00000$' && grep -q '^teapot,twolevel,' bench_egl/results.csv && ! grep '^teapot,twolevel,' bench_egl/results.csv | grep -qv ',0.00000,0,[0-9]*$'"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench_smoke_egl PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")
  # The segment-pass breakdown (breakdown.sh driving gridshadow-bench) still parses its timings.
  add_test(NAME breakdown_segments_smoke COMMAND sh -c
    "sh '${PROJECT_SOURCE_DIR}/tools/bench/breakdown.sh' '$<TARGET_FILE:gridshadow-bench>' teapot 1 --size 96 --repeat 1 > breakdown_segments.txt && grep -q '^full [0-9.]* ms' breakdown_segments.txt && grep -q '^walk [0-9.]* ms' breakdown_segments.txt"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(breakdown_segments_smoke PROPERTIES TIMEOUT 300)
endif()
# The frame-time breakdown's shader cuts must still find the lines they replace.
add_test(NAME breakdown_smoke COMMAND sh -c
  "sh '${PROJECT_SOURCE_DIR}/tools/bench/breakdown.sh' '$<TARGET_FILE:gridshadow-render>' '${PROJECT_SOURCE_DIR}/meshes/teapot.obj' 1 --size 96x96 > breakdown.txt && grep -q '^full [0-9.]* ms' breakdown.txt && grep -q '^nofine [0-9.]* ms' breakdown.txt"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(breakdown_smoke PROPERTIES TIMEOUT 300)
if(TARGET gridshadow-microbench)
  add_test(NAME microbench_smoke COMMAND gridshadow-microbench --benchmark_min_time=0.01)
endif()

# Fuzz targets' corpus replay (every build) and the libFuzzer executables (-DGRIDSHADOW_FUZZ=ON).
add_subdirectory(fuzz)

# Every bad input through the real command-line tools: exit 1, one line "error: FILE: reason",
# nothing left behind (`sh tests/errors_table.sh build/tools . WORK --markdown` prints the table
# of docs/errors.md). Mounts small tmpfs for the full-disk and read-only rows where allowed.
add_test(NAME errors_table COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/errors_table.sh
  $<TARGET_FILE_DIR:gridshadow-preprocess> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/errors_work)
set_tests_properties(errors_table PROPERTIES TIMEOUT 300
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# docs/cli.md quotes every program's --help exactly (tools/cli_reference.sh --update rewrites it).
add_test(NAME cli_reference COMMAND sh ${PROJECT_SOURCE_DIR}/tools/cli_reference.sh ${CMAKE_BINARY_DIR})

# gridshadow-render and the viewer are clients of the public API: their includes say so, and the
# check refuses a file that reaches past it.
add_test(NAME tools_use_public_api COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools_use_public_api.sh ${PROJECT_SOURCE_DIR})
add_test(NAME tools_use_public_api_bites COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools_use_public_api.sh
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/broken/tool_with_internal_include.cpp)
set_tests_properties(tools_use_public_api_bites PROPERTIES WILL_FAIL TRUE)

# The runtime's layers include only downwards (the GL layer nothing of the renderers above it);
# the check refuses a planted GL-layer header that includes the render layer.
add_test(NAME layering COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_bites COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/broken/gl_includes_render.hpp gl)
set_tests_properties(layering_bites PROPERTIES WILL_FAIL TRUE)

# kill -9 while building and while writing leaves no partial .gsg; stale temporaries are cleaned.
add_test(NAME faults COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_faults.sh
  $<TARGET_FILE_DIR:gridshadow-preprocess> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faults_work)
set_tests_properties(faults PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# The glTF scenes in meshes/ are what gridshadow-scenes writes, byte for byte (they do not rot).
add_test(NAME generated_scenes_match COMMAND sh -c
  "set -e; for s in city_block room rock; do $<TARGET_FILE:gridshadow-scenes> $s -o ${CMAKE_CURRENT_BINARY_DIR}/$s.glb >/dev/null; \
   cmp ${CMAKE_CURRENT_BINARY_DIR}/$s.glb ${PROJECT_SOURCE_DIR}/meshes/$s.glb; done")

# The same input gives the same .gsg bytes twice and on one core (taskset -c 0).
add_test(NAME determinism COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_determinism.sh
  $<TARGET_FILE_DIR:gridshadow-preprocess> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/determinism_work)
set_tests_properties(determinism PROPERTIES TIMEOUT 300)
