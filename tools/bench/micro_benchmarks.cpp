// Google Benchmark for the micro parts: the exact overlap test, one triangle assignment pass,
// the CPU mirror's grid walk and one DDA step of it, and texture packing.
#include <benchmark/benchmark.h>

#include <random>

#include "cpu_traverse.hpp"
#include "empty_reach.hpp"
#include "grid_builder.hpp"
#include "scene.hpp"
#include "scene_packing.hpp"
#include "voxelize.hpp"

namespace gridshadow {
namespace {

const SceneGeometry& teapot() {
    static const SceneGeometry g = load_scene_input(std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj", {}).geometry;
    return g;
}

const GridScene& teapot_grid() {
    static const GridScene gs = [] {
        BuildReport r;
        return GridScene{teapot(), build_grid(teapot(), BuildOptions{}, r), {}};
    }();
    return gs;
}

void BM_ExactTriangleBoxOverlap(benchmark::State& state) {
    const auto& tris = teapot().triangles;
    const Box3d box{{-0.3, -0.2, 1.0}, {0.4, 0.5, 1.6}};
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        hits += exact_triangle_box_overlap(tris[i], box);
        i = (i + 1) % (tris.size() - 2);
    }
    benchmark::DoNotOptimize(hits);
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ExactTriangleBoxOverlap);

void BM_BuildTeapotGrid(benchmark::State& state) {
    BuildOptions opt;
    opt.budget = static_cast<uint32_t>(state.range(0));
    for (auto _ : state) {
        BuildReport r;
        benchmark::DoNotOptimize(build_grid(teapot(), opt, r));
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * teapot().triangles.size()));
}
BENCHMARK(BM_BuildTeapotGrid)->Arg(8)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_CpuShadowRay(benchmark::State& state) {
    const GridScene& gs = teapot_grid();
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-4.0f, 4.0f);
    std::vector<ShadowRay> rays(4096);
    for (ShadowRay& r : rays) {
        r.origin = glm::vec3(u(rng), u(rng), 0.0f);
        r.dir = glm::vec3(-4.0f, -2.0f, 11.0f) - r.origin;
    }
    std::size_t i = 0, blocked = 0;
    for (auto _ : state) {
        blocked += trace_shadow_ray_cpu(gs, rays[i]);
        i = (i + 1) % rays.size();
    }
    benchmark::DoNotOptimize(blocked);
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_CpuShadowRay);

// One DDA step of the CPU mirror's walk: a uniform grid of range(0)^3 cells, empty but for two
// tiny triangles in opposite corners, crossed by segments from face to face; items are cells
// visited, so items/s is steps/s. range(1) = 1: jumps through empty space (each move leaves the
// cube of empty cells its reach guarantees), 0: a step per cell.
void BM_DdaStep(benchmark::State& state) {
    const int res = static_cast<int>(state.range(0));
    const bool jumps = state.range(1) != 0;
    SceneGeometry scene;
    scene.triangles = {Triangle{glm::vec3(0.0f), glm::vec3(0.01f, 0.0f, 0.0f), glm::vec3(0.0f, 0.01f, 0.0f)},
                       Triangle{glm::vec3(1.0f), glm::vec3(0.99f, 1.0f, 1.0f), glm::vec3(1.0f, 0.99f, 1.0f)}};
    scene.caster = {1, 1};
    BuildOptions opt;
    opt.uniform_resolution = res;
    BuildReport r;
    GridScene gs{scene, build_grid(scene, opt, r)};
    if (jumps) gs.grid.empty_reach = compute_empty_reach(gs.grid);
    TraceSwitches sw;
    sw.jump_empty = jumps;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.2f, 0.8f);
    std::vector<ShadowRay> rays(1024);
    for (ShadowRay& ray : rays) {
        ray.origin = glm::vec3(u(rng), u(rng), 0.001f);
        ray.dir = glm::vec3(u(rng), u(rng), 0.999f) - ray.origin;
    }
    std::size_t i = 0;
    int64_t cells = 0;
    for (auto _ : state) {
        TraceCounters k;
        benchmark::DoNotOptimize(trace_shadow_ray_cpu(gs, rays[i], sw, &k));
        cells += k.coarse_steps + k.fine_steps;
        i = (i + 1) % rays.size();
    }
    state.SetItemsProcessed(cells);
    state.counters["cells_per_ray"] = static_cast<double>(cells) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DdaStep)->Args({16, 0})->Args({64, 0})->Args({64, 1});

// The chessboard distance transform build_grid and the .gsg reader run over every cell (its
// share of a build: the cells per second against BM_BuildTeapotGrid's triangles per second).
void BM_EmptyReach(benchmark::State& state) {
    BuildOptions opt;
    opt.budget = static_cast<uint32_t>(state.range(0));
    BuildReport r;
    const TwoLevelGrid g = build_grid(teapot(), opt, r);
    for (auto _ : state) benchmark::DoNotOptimize(compute_empty_reach(g));
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * g.cells.size()));
}
BENCHMARK(BM_EmptyReach)->Arg(8)->Arg(32)->Unit(benchmark::kMicrosecond);

void BM_PackScene(benchmark::State& state) {
    const TextureLimits limits{134217728, 16384, 2048};
    for (auto _ : state) benchmark::DoNotOptimize(pack_scene(teapot_grid(), limits.capped(static_cast<int>(state.range(0)))));
}
BENCHMARK(BM_PackScene)->Arg(64)->Arg(16384)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gridshadow

BENCHMARK_MAIN();
