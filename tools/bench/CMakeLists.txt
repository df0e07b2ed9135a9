# gridshadow-bench and the micro benchmarks. Embree 3 is the CPU anchor here (the preprocessor
# already requires it: the BVH peer's builder).
# The bench's report (summary tables, plots): no GL, no Embree, so its tests build everywhere.
find_package(nlohmann_json CONFIG REQUIRED)
# The SIMD model replays the CPU mirror (gridshadow_trace: no GL either).
add_library(gridshadow_bench_report STATIC bench_summary.cpp bench_plots.cpp simd_model.cpp)
target_include_directories(gridshadow_bench_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridshadow_bench_report PUBLIC gridshadow_trace nlohmann_json::nlohmann_json fmt::fmt PRIVATE gridshadow_warnings)

find_package(embree 3 CONFIG REQUIRED)
find_package(benchmark CONFIG)
add_executable(gridshadow-bench gridshadow_bench.cpp bench_scenes.cpp embree_anchor.cpp cpu_mirror_anchor.cpp library_paths.cpp
  row_log.cpp soft_bench.cpp)
target_link_libraries(gridshadow-bench PRIVATE gridshadow_bench_report gridshadow_tools gridshadow_teapot embree CLI11::CLI11 TBB::tbb gridshadow_warnings)
target_compile_definitions(gridshadow-bench PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(benchmark_FOUND)
  add_executable(gridshadow-microbench micro_benchmarks.cpp)
  target_link_libraries(gridshadow-microbench PRIVATE gridshadow_preprocess benchmark::benchmark gridshadow_warnings)
  target_compile_definitions(gridshadow-microbench PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
