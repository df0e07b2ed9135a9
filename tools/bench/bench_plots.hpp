#pragma once
// gridshadow-bench's plots: the Pareto front of frame time against error per scene, frame time
// and GPU memory against the budget, and the build's scaling on log-log axes with its fitted
// line. gnuplot draws them from the run's CSV files and the data written here.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace gridshadow::bench {

/// One measured configuration as the Pareto plot sees it.
struct ErrorPoint {
    std::string scene, method, param;
    double frame_ms = 0, mismatched_pct = 0;
};

/// Per scene, the points no other point of that scene beats: none is as fast and at most as
/// wrong with one of the two strictly better. Of equal points one is kept. Ordered by scene
/// (first appearance), then by frame time.
[[nodiscard]] std::vector<ErrorPoint> pareto_front(const std::vector<ErrorPoint>& points);

/// Least-squares line through (log x, log y) of the points with x, y > 0:
/// y ~ exp(intercept) * x^slope. `points` counts those used; below 2 (or a single x) there is
/// no line: slope 0, points <= 1.
struct LogLogFit {
    double slope = 0, intercept = 0;
    int points = 0;
};
[[nodiscard]] LogLogFit loglog_fit(const std::vector<std::pair<double, double>>& xy);

/// From `results` (results.json's object) writes DIR/pareto_front.csv and DIR/plots.gp next to
/// the run's results.csv and scaling.csv, and runs gnuplot there where it is installed (its
/// errors on stderr). Returns the PNGs written: none without gnuplot or where it fails; no Pareto
/// plot for a run without the error check, no budget plot without a budget sweep, no scaling
/// plot with fewer than two build sizes.
std::vector<std::string> write_plots(const std::string& dir, const nlohmann::json& results);

}  // namespace gridshadow::bench
