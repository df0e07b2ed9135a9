#pragma once
// Loading a scene and building grids off the main thread, so the window keeps drawing (and shows
// progress) while the CGAL builder runs. GL stays on the main thread: a job only produces CPU
// data, which the main thread uploads when it takes the result.

#include <atomic>
#include <chrono>
#include <compare>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "grid_stats.hpp"
#include "render_inputs.hpp"

namespace gridshadow::viewer {

/// Which grid a method traces: twolevel at a budget, uniform at a resolution, or the single cell
/// that brute force and the shadow map use. Unused parameters are zero so keys compare equal.
struct GridKey {
    Method kind = Method::twolevel;  ///< twolevel, uniform or brute (brute also stands for shadowmap)
    uint32_t budget = 0;             ///< twolevel only
    int uniform_resolution = 0;      ///< uniform only
    auto operator<=>(const GridKey&) const = default;
};

/// The grid `method` needs with these parameters.
[[nodiscard]] GridKey grid_key(Method method, uint32_t budget, int uniform_resolution);

/// What a finished job hands back.
struct SceneJobResult {
    /// Loads: the new scene with its grid. Rebuilds: the same scene with the new grid.
    std::optional<PreparedScene> prepared;
    bool is_load = false;
    std::filesystem::path input;
    GridKey key;
    GridStats stats;
    /// Non-empty when the job failed (one line); `prepared` is then unusable.
    std::string error;
};

/// One background job at a time. The owner polls running()/progress() each frame and calls
/// take_result() once finished() says so.
class SceneJob {
public:
    /// `wake` is called from the worker when it finishes (glfwPostEmptyEvent), so a main loop
    /// blocked in glfwWaitEvents comes round to take the result.
    explicit SceneJob(std::function<void()> wake) : wake_(std::move(wake)) {}
    ~SceneJob();
    SceneJob(const SceneJob&) = delete;
    SceneJob& operator=(const SceneJob&) = delete;

    /// Loads `input` (.gsg, mesh, scene) and builds the grid for `request` (a .gsg keeps its own
    /// grid when the request gives no budget).
    void start_load(const std::filesystem::path& input, const GridRequest& request);
    /// Builds the grid `key` names for a copy of `scene` (the caller keeps drawing the original).
    void start_rebuild(const PreparedScene& scene, const GridKey& key);

    [[nodiscard]] bool running() const { return thread_.joinable(); }
    [[nodiscard]] bool finished() const { return done_.load(std::memory_order_acquire); }
    /// Fraction done in [0, 1] as the builder reports it.
    [[nodiscard]] double progress() const { return progress_.load(std::memory_order_relaxed); }
    /// What the job is doing, for the HUD ("loading teapot.obj", "building twolevel, budget 16").
    [[nodiscard]] const std::string& description() const { return description_; }
    /// Seconds since the job started (loading has no progress to report, only time).
    [[nodiscard]] double elapsed_seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    }

    /// Joins the finished worker and hands over its result. Only after finished().
    [[nodiscard]] SceneJobResult take_result();

private:
    void launch(std::function<void(SceneJobResult&)> work);

    std::function<void()> wake_;
    std::thread thread_;
    std::atomic<bool> done_{false};
    std::atomic<double> progress_{0.0};
    std::string description_;
    std::chrono::steady_clock::time_point started_{};
    // Written by the worker before done_ is released, read by the owner after acquiring it.
    SceneJobResult result_;
};

}  // namespace gridshadow::viewer
