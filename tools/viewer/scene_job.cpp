#include "scene_job.hpp"

#include <fmt/format.h>

namespace gridshadow::viewer {
namespace {

GridRequest request_for(const GridKey& key) {
    GridRequest r;
    r.method = key.kind;
    if (key.kind == Method::twolevel) r.budget = key.budget;
    if (key.kind == Method::uniform) r.uniform_resolution = key.uniform_resolution;
    return r;
}

// The key a grid actually has after prepare_scene (a .gsg may keep its own budget).
GridKey key_of(const GridRequest& request, const ShadowGrid& grid) {
    GridKey k = grid_key(request.method, grid.budget(), request.uniform_resolution);
    if (k.kind == Method::twolevel && k.budget == 0) k.budget = request.budget.value_or(BuildSettings{}.budget);
    return k;
}

std::string key_text(const GridKey& k) {
    switch (k.kind) {
        case Method::twolevel: return fmt::format("twolevel grid, budget {}", k.budget);
        case Method::uniform: return fmt::format("uniform grid {}³", k.uniform_resolution);
        case Method::bvh: return "BVH";
        default: return "single cell";
    }
}

}  // namespace

GridKey grid_key(Method method, uint32_t budget, int uniform_resolution) {
    switch (method) {
        case Method::twolevel: return {Method::twolevel, budget, 0};
        case Method::uniform: return {Method::uniform, 0, uniform_resolution};
        case Method::bvh: return {Method::bvh, 0, 0};
        case Method::brute:
        case Method::shadowmap:
        case Method::pcss: break;
    }
    return {Method::brute, 0, 0};
}

SceneJob::~SceneJob() {
    if (thread_.joinable()) thread_.join();
}

void SceneJob::launch(std::function<void(SceneJobResult&)> work) {
    if (thread_.joinable()) thread_.join();
    done_.store(false);
    progress_.store(0.0);
    result_ = {};
    started_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this, work = std::move(work)] {
        try {
            work(result_);
        } catch (const std::exception& e) {
            result_.error = e.what();
        }
        progress_.store(1.0);
        done_.store(true, std::memory_order_release);
        if (wake_) wake_();
    });
}

void SceneJob::start_load(const std::filesystem::path& input, const GridRequest& request) {
    description_ = fmt::format("loading {}", input.filename().string());
    GridRequest r = request;
    r.build.progress = [this](double f) { progress_.store(f, std::memory_order_relaxed); };
    launch([input, r](SceneJobResult& out) {
        out.is_load = true;
        out.input = input;
        out.prepared = prepare_scene(input, r);
        out.key = key_of(r, out.prepared->grid);
        out.stats = compute_grid_stats(out.prepared->gs().grid, out.key.budget ? out.key.budget : 32);
    });
}

void SceneJob::start_rebuild(const PreparedScene& scene, const GridKey& key) {
    description_ = fmt::format("building the {}", key_text(key));
    PreparedScene copy = scene;  // shares the scene; the rebuild makes its own
    GridRequest r = request_for(key);
    r.build.progress = [this](double f) { progress_.store(f, std::memory_order_relaxed); };
    launch([copy = std::move(copy), r, key](SceneJobResult& out) mutable {
        rebuild_grid(copy, r);
        out.prepared = std::move(copy);
        out.key = key;
        out.stats = compute_grid_stats(out.prepared->gs().grid, key.budget ? key.budget : 32);
    });
}

SceneJobResult SceneJob::take_result() {
    if (thread_.joinable()) thread_.join();
    done_.store(false);
    return std::move(result_);
}

}  // namespace gridshadow::viewer
