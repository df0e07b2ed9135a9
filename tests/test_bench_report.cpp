// gridshadow-bench's report: the Pareto front its plot draws and the log-log fit of the build's
// scaling, each against its definition computed the slow way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "bench_plots.hpp"
#include "bench_summary.hpp"

namespace gridshadow::bench {
namespace {

bool dominates(const ErrorPoint& a, const ErrorPoint& b) {
    return a.scene == b.scene && a.frame_ms <= b.frame_ms && a.mismatched_pct <= b.mismatched_pct &&
           (a.frame_ms < b.frame_ms || a.mismatched_pct < b.mismatched_pct);
}

bool same_values(const ErrorPoint& a, const ErrorPoint& b) {
    return a.scene == b.scene && a.frame_ms == b.frame_ms && a.mismatched_pct == b.mismatched_pct;
}

// What is wrong with `front` as the Pareto front of `points` (empty: nothing), straight from the
// definition: every undominated point is on it once (one of several equal points), nothing
// dominated is, and each scene's part is ordered by frame time.
std::string front_errors(const std::vector<ErrorPoint>& points, const std::vector<ErrorPoint>& front) {
    for (const ErrorPoint& f : front) {
        const bool measured = std::any_of(points.begin(), points.end(), [&](const ErrorPoint& p) {
            return same_values(p, f) && p.method == f.method && p.param == f.param;
        });
        if (!measured) return "a point on the front that was not measured: " + f.method + " " + f.param;
        for (const ErrorPoint& p : points)
            if (dominates(p, f)) return "a dominated point is on the front: " + f.method + " " + f.param;
    }
    for (const ErrorPoint& p : points) {
        bool dominated = false;
        for (const ErrorPoint& q : points) dominated = dominated || dominates(q, p);
        int copies = 0;
        for (const ErrorPoint& f : front) copies += same_values(f, p);
        if (!dominated && copies != 1)
            return "an undominated point is on the front " + std::to_string(copies) + " times: " + p.method + " " + p.param;
    }
    std::vector<std::string> seen;  // each scene's part in one piece, fastest first
    for (std::size_t i = 0; i < front.size(); ++i) {
        if (i > 0 && front[i].scene == front[i - 1].scene) {
            if (front[i].frame_ms < front[i - 1].frame_ms) return "front out of order";
        } else if (std::find(seen.begin(), seen.end(), front[i].scene) != seen.end()) {
            return "scene " + front[i].scene + " split on the front";
        } else {
            seen.push_back(front[i].scene);
        }
    }
    return "";
}

// Deliberately broken: keeps a point that is only as good as the best so far (<= instead of <),
// so a slower point at the same error joins the front.
std::vector<ErrorPoint> front_keeping_ties(std::vector<ErrorPoint> v) {
    std::stable_sort(v.begin(), v.end(), [](const ErrorPoint& a, const ErrorPoint& b) {
        return a.frame_ms != b.frame_ms ? a.frame_ms < b.frame_ms : a.mismatched_pct < b.mismatched_pct;
    });
    std::vector<ErrorPoint> front;
    for (const ErrorPoint& p : v)
        if (front.empty() || p.mismatched_pct <= front.back().mismatched_pct) front.push_back(p);
    return front;
}

TEST(BenchReport, ParetoFrontOfABenchLikeScene) {
    // Shadow maps fast and wrong, exact grids slower at 0 %, one of them slower than another.
    const std::vector<ErrorPoint> points{
        {"teapot", "shadowmap", "512/0.002", 18.5, 2.36}, {"teapot", "shadowmap", "1024/0.002", 21.0, 0.90},
        {"teapot", "shadowmap", "2048/0.0005", 30.0, 1.10}, {"teapot", "twolevel", "32", 43.0, 0.0},
        {"teapot", "uniform", "32", 46.5, 0.0},         {"teapot", "brute", "", 15090.0, 0.0}};
    const std::vector<ErrorPoint> front = pareto_front(points);
    ASSERT_EQ(front.size(), 3u);
    EXPECT_EQ(front[0].param, "512/0.002");
    EXPECT_EQ(front[1].param, "1024/0.002");
    EXPECT_EQ(front[2].method, "twolevel");
    EXPECT_EQ(front_errors(points, front), "");
    // The broken front keeps uniform and brute (as exact as twolevel, only slower): the check sees it.
    const std::string broken = front_errors(points, front_keeping_ties(points));
    EXPECT_NE(broken, "");
    std::cout << "[ broken   ] front keeping ties: " << broken << "\n";
}

TEST(BenchReport, ParetoFrontMatchesItsDefinitionOnRandomPoints) {
    std::mt19937 rng(7);
    // Coarse values, so equal times, equal errors and equal points all occur.
    std::uniform_int_distribution<int> ms(1, 12), err(0, 6), scene(0, 2);
    const char* scenes[] = {"teapot", "stadium", "teapot_1m"};
    int broken_caught = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<ErrorPoint> points;
        const int n = 1 + trial % 25;
        for (int i = 0; i < n; ++i)
            points.push_back({scenes[scene(rng)], "m", std::to_string(i), 10.0 * ms(rng), 0.5 * err(rng)});
        ASSERT_EQ(front_errors(points, pareto_front(points)), "") << "trial " << trial;
        // One scene at a time for the broken variant, which knows no scenes.
        std::vector<ErrorPoint> one;
        for (const ErrorPoint& p : points)
            if (p.scene == points[0].scene) one.push_back(p);
        broken_caught += front_errors(one, front_keeping_ties(one)) != "";
    }
    EXPECT_GT(broken_caught, 50);
    std::cout << "[ broken   ] front keeping ties caught in " << broken_caught << " of 300 trials\n";
}

// Deliberately broken: the slope of y against x, not of log y against log x.
LogLogFit linear_fit(const std::vector<std::pair<double, double>>& xy) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : xy) sx += x, sy += y, sxx += x * x, sxy += x * y;
    const double n = static_cast<double>(xy.size());
    return {(n * sxy - sx * sy) / (n * sxx - sx * sx), 0.0, static_cast<int>(xy.size())};
}

TEST(BenchReport, LogLogFitRecoversAPowerLaw) {
    for (const double slope : {0.886, 1.5}) {
        std::vector<std::pair<double, double>> xy;
        for (const double n : {992.0, 4032.0, 16256.0, 65280.0, 261632.0, 999002.0, 3998000.0})
            xy.emplace_back(n, 3e-6 * std::pow(n, slope));
        const LogLogFit f = loglog_fit(xy);
        EXPECT_NEAR(f.slope, slope, 1e-9);
        EXPECT_NEAR(f.intercept, std::log(3e-6), 1e-7);
        EXPECT_EQ(f.points, 7);
        // Points without a logarithm are left out, not turned into NaN.
        xy.emplace_back(0.0, 1.0);
        xy.emplace_back(5000.0, -1.0);
        EXPECT_NEAR(loglog_fit(xy).slope, slope, 1e-9);
        EXPECT_EQ(loglog_fit(xy).points, 7);
        xy.resize(7);
        // The same check on the broken fit fires.
        EXPECT_GT(std::abs(linear_fit(xy).slope - slope), 0.1);
    }
    EXPECT_EQ(loglog_fit({}).points, 0);
    EXPECT_EQ(loglog_fit({{1000.0, 0.5}}).points, 1);
    const LogLogFit one_x = loglog_fit({{1000.0, 0.5}, {1000.0, 0.7}});  // one x: no line
    EXPECT_EQ(one_x.slope, 0.0);
    EXPECT_LE(one_x.points, 1);
}

nlohmann::json row(const std::string& method, const std::string& param, double ms, double pct) {
    return {{"method", method}, {"param", param}, {"frame_ms", ms}, {"mismatched_pct", pct}};
}

// Deliberately broken: the map whose frame time is closest, however wrong (the rule before).
int closest_map(const std::vector<nlohmann::json>& runs, double ms) {
    int best = -1;
    for (std::size_t i = 0; i < runs.size(); ++i)
        if (runs[i]["method"] == "shadowmap" &&
            (best < 0 || std::abs(runs[i]["frame_ms"].get<double>() - ms) <
                             std::abs(runs[static_cast<std::size_t>(best)]["frame_ms"].get<double>() - ms)))
            best = static_cast<int>(i);
    return best;
}

TEST(BenchReport, ShadowMapAtEqualTimeIsTheLeastWrongNoSlower) {
    const std::vector<nlohmann::json> runs{row("twolevel", "32", 41.0, 0.0), row("shadowmap", "4096/0.0005", 40.5, 0.51),
                                           row("shadowmap", "2048/0.008", 35.0, 0.077), row("shadowmap", "8192/0.008", 44.0, 0.037),
                                           row("uniform", "32", 30.0, 0.0)};
    EXPECT_EQ(shadow_map_at_equal_time(runs, 41.0), 2);  // 0.077 % at 35 ms, not 0.51 % at 40.5
    EXPECT_EQ(shadow_map_at_equal_time(runs, 20.0), 2);  // none that fast: the fastest map
    EXPECT_EQ(shadow_map_at_equal_time(runs, 50.0), 3);
    EXPECT_EQ(shadow_map_at_equal_time({row("twolevel", "32", 41.0, 0.0)}, 41.0), -1);
    // The closest frame time picks the 0.51 % map: the check sees it.
    EXPECT_NE(closest_map(runs, 41.0), shadow_map_at_equal_time(runs, 41.0));
    // Equally wrong maps (the stadium's): the faster, whichever comes first.
    const std::vector<nlohmann::json> tie{row("shadowmap", "512/0.0005", 18.0, 4.556), row("shadowmap", "512/0.002", 16.3, 4.556),
                                          row("shadowmap", "1024/0.002", 17.0, 4.556)};
    EXPECT_EQ(shadow_map_at_equal_time(tie, 57.0), 1);
}

}  // namespace
}  // namespace gridshadow::bench
