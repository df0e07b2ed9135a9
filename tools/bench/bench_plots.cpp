#include "bench_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include <fmt/format.h>

namespace gridshadow::bench {

std::vector<ErrorPoint> pareto_front(const std::vector<ErrorPoint>& points) {
    std::vector<std::string> scenes;
    std::map<std::string, std::vector<ErrorPoint>> by_scene;
    for (const ErrorPoint& p : points) {
        if (!by_scene.contains(p.scene)) scenes.push_back(p.scene);
        by_scene[p.scene].push_back(p);
    }
    std::vector<ErrorPoint> front;
    for (const std::string& s : scenes) {
        std::vector<ErrorPoint>& v = by_scene[s];
        // Fastest first, the less wrong first among equally fast: a point is on the front exactly
        // when it is less wrong than every point before it.
        std::stable_sort(v.begin(), v.end(), [](const ErrorPoint& a, const ErrorPoint& b) {
            return a.frame_ms != b.frame_ms ? a.frame_ms < b.frame_ms : a.mismatched_pct < b.mismatched_pct;
        });
        bool any = false;
        double best = 0;
        for (const ErrorPoint& p : v)
            if (!any || p.mismatched_pct < best) {
                front.push_back(p);
                best = p.mismatched_pct;
                any = true;
            }
    }
    return front;
}

LogLogFit loglog_fit(const std::vector<std::pair<double, double>>& xy) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : xy) {
        const double lx = std::log(x), ly = std::log(y);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    const double n = static_cast<double>(xy.size());
    const double det = n * sxx - sx * sx;
    LogLogFit f;
    if (xy.size() < 2 || det <= 1e-12 * std::max(1.0, n * sxx)) return f;
    f.slope = (n * sxy - sx * sy) / det;
    f.intercept = (sy - f.slope * sx) / n;
    return f;
}

namespace {

// Scenes in the order the run measured them.
std::vector<std::string> scenes_of(const nlohmann::json& runs) {
    std::vector<std::string> s;
    for (const auto& r : runs) {
        const std::string name = r["scene"].get<std::string>();
        if (std::find(s.begin(), s.end(), name) == s.end()) s.push_back(name);
    }
    return s;
}

std::string words(const std::vector<std::string>& v) {
    std::string w;
    for (const std::string& s : v) w += (w.empty() ? "" : " ") + s;
    return w;
}

// results.csv columns: 3 param, 6 gpu_bytes, 7 frame_ms, 14 mismatched_pct. Errors on a log axis
// (shadow maps span 0.01-5 %), exact rows on a line of their own below the smallest error.
std::string pareto_script(const std::string& dir, int size, const std::vector<std::string>& scenes, double exact_line) {
    const int cols = static_cast<int>(std::min<std::size_t>(3, scenes.size()));
    const int rows = static_cast<int>((scenes.size() + 2) / 3);
    std::string gp = fmt::format(
        "set output '{0}/pareto.png'\n"
        "set terminal pngcairo size {1},{2} noenhanced font ',10'\n"
        "set multiplot layout {3},{4} title 'Frame time against error (exact reference), {5}x{5}: every configuration "
        "and the Pareto front (none both faster and less wrong)'\n"
        "exact = {6:g}\n"
        "err(e) = e > 0 ? e : exact\n"
        "set logscale xy\n"
        "set xlabel 'frame ms (median)'\nset ylabel 'mismatched pixels (% of traced)'\n"
        "set yrange [exact / 2:*]\nset format y '%g'\nset ytics add ('exact' exact)\n"
        "set key top right font ',9' samplen 2\n",
        dir, 440 * cols, 380 * rows + 40, rows, cols, size, exact_line);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string& s = scenes[i];
        if (i == 1) gp += "unset key\n";
        auto rows_of = [&](const std::string& m) { return fmt::format("'< grep \"^{},{},\" {}/results.csv'", s, m, dir); };
        gp += fmt::format(
            "set title '{0}'\n"
            "plot {1} using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \\\n"
            "  {2} using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \\\n"
            "  {3} using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \\\n"
            "  {4} using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \\\n"
            "  '< grep \"^{0},\" {5}/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \\\n"
            "  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle\n",
            s, rows_of("twolevel"), rows_of("uniform"), rows_of("brute"), rows_of("shadowmap"), dir);
    }
    return gp + "unset multiplot\nunset logscale\nset yrange [*:*]\nset format y\nset ytics autofreq\nunset title\n";
}

std::string budget_script(const std::string& dir, const std::vector<std::string>& scenes) {
    // The budget sweep's rows: param a plain number (the density rows carry "32 c=...").
    return fmt::format(
        "set output '{0}/budget.png'\n"
        "set terminal pngcairo size 900,760 noenhanced font ',10'\n"
        "scenes = '{1}'\n"
        "budget_rows(s) = sprintf('< grep \"^%s,twolevel,[0-9]*,\" {0}/results.csv', s)\n"
        "set multiplot layout 2,1 title 'twolevel: frame time and GPU memory against the triangle budget'\n"
        "set logscale x 2\nset xrange [3:180]\nset xtics (4, 8, 16, 32, 64, 128)\n"
        "set key outside right font ',9'\n"
        "unset logscale y\nset ylabel 'frame ms (median)'\nunset xlabel\n"
        "plot for [i=1:words(scenes)] budget_rows(word(scenes, i)) using 3:7 with linespoints pt 7 lc i title word(scenes, i)\n"
        "set logscale y\nset offsets 0, 0, graph 0.04, graph 0.04\nset ylabel 'GPU memory (MB)'\nset xlabel 'budget (most triangles per voxel)'\n"
        "plot for [i=1:words(scenes)] budget_rows(word(scenes, i)) using 3:($6/1e6) with linespoints pt 5 dt 2 lc i title word(scenes, i)\n"
        "unset multiplot\nunset logscale\nunset offsets\nunset xrange\nset xtics autofreq\n",
        dir, words(scenes));
}

std::string scaling_script(const std::string& dir, const LogLogFit& fit) {
    return fmt::format(
        "set output '{0}/scaling.png'\n"
        "set terminal pngcairo size 800,600 noenhanced font ',10'\n"
        "set title sprintf('Grid build time against triangles: log-log slope %.3f', {1})\n"
        "set xlabel 'triangles'\nset ylabel 'build seconds (median)'\n"
        "set logscale xy\nset key inside top left\n"
        "fit_line(x) = exp({2}) * x**{1}\n"
        "plot '{0}/scaling.csv' using 1:2 skip 1 with points pt 7 ps 1.2 lc rgb '#8b1fa9' title 'grid build (budget 32)', \\\n"
        "  fit_line(x) with lines lc rgb 'black' dt 2 title sprintf('least-squares fit, slope %.3f', {1})\n",
        dir, fit.slope, fit.intercept);
}

}  // namespace

std::vector<std::string> write_plots(const std::string& dir, const nlohmann::json& results) {
    const nlohmann::json& runs = results["runs"];
    const std::vector<std::string> scenes = scenes_of(runs);
    const bool checked = results.value("checked", true);
    std::string gp = "set datafile separator ','\nset grid\n";
    std::vector<std::string> pngs;
    if (checked && !scenes.empty()) {
        std::vector<ErrorPoint> points;
        for (const auto& r : runs)
            points.push_back({r["scene"].get<std::string>(), r["method"].get<std::string>(), r["param"].get<std::string>(),
                              r["frame_ms"].get<double>(), r["mismatched_pct"].get<double>()});
        std::ofstream csv(dir + "/pareto_front.csv");
        csv << "scene,method,param,frame_ms,mismatched_pct\n";
        for (const ErrorPoint& p : pareto_front(points))
            csv << fmt::format("{},{},{},{},{}\n", p.scene, p.method, p.param, p.frame_ms, p.mismatched_pct);
        // A decade below the smallest error any configuration made.
        double smallest = 1.0;
        for (const ErrorPoint& p : points)
            if (p.mismatched_pct > 0) smallest = std::min(smallest, p.mismatched_pct);
        gp += pareto_script(dir, results.value("size", 0), scenes, std::pow(10.0, std::floor(std::log10(smallest)) - 1.0));
        pngs.push_back(dir + "/pareto.png");
    }
    if (!scenes.empty()) {
        gp += budget_script(dir, scenes);
        pngs.push_back(dir + "/budget.png");
    }
    std::vector<std::pair<double, double>> xy;
    for (const auto& p : results["preprocess_scaling"]["points"])
        xy.emplace_back(p["triangles"].get<double>(), p["build_s"].get<double>());
    if (xy.size() >= 2) {
        gp += scaling_script(dir, loglog_fit(xy));
        pngs.push_back(dir + "/scaling.png");
    }
    std::ofstream(dir + "/plots.gp") << gp;
    if (pngs.empty() || std::system("command -v gnuplot >/dev/null 2>&1") != 0 ||
        std::system(("gnuplot '" + dir + "/plots.gp' 2>/dev/null").c_str()) != 0)
        return {};
    return pngs;
}

}  // namespace gridshadow::bench
