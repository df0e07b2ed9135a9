#include "bench_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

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
    LogLogFit f;
    for (const auto& [x, y] : xy) {
        if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;  // no logarithm
        const double lx = std::log(x), ly = std::log(y);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
        ++f.points;
    }
    const double n = static_cast<double>(f.points);
    const double det = n * sxx - sx * sx;
    if (f.points < 2 || det <= 1e-12 * std::max(1.0, n * sxx)) {
        f.points = std::min(f.points, 1);  // one x: no line
        return f;
    }
    f.slope = (n * sxy - sx * sy) / det;
    f.intercept = (sy - f.slope * sx) / n;
    return f;
}

namespace {

// Scenes in the order the run measured them.
std::vector<std::string> scenes_of(const nlohmann::json& runs) {
    std::vector<std::string> s;
    for (const auto& r : runs) {
        const std::string name = r.at("scene").get<std::string>();
        if (std::find(s.begin(), s.end(), name) == s.end()) s.push_back(name);
    }
    return s;
}

bool has_row(const nlohmann::json& runs, const std::string& scene, const std::string& method) {
    return std::any_of(runs.begin(), runs.end(), [&](const nlohmann::json& r) {
        return r.at("scene").get<std::string>() == scene && r.at("method").get<std::string>() == method;
    });
}

// A row of the budget sweep: twolevel with a plain budget as its parameter (the density rows'
// parameters read "32 c=1/64 f=4").
bool is_budget_row(const nlohmann::json& r) {
    const std::string p = r.at("param").get<std::string>();
    return r.at("method").get<std::string>() == "twolevel" && !p.empty() &&
           std::all_of(p.begin(), p.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The script runs in the run's directory and reads its CSV files by name, selecting rows in
// gnuplot itself (NaN elsewhere): no path and no scene name passes through a shell.
// results.csv columns: 1 scene, 2 method, 3 param, 6 gpu_bytes, 7 frame_ms, 14 mismatched_pct.
const char* kSelect =
    "row(s, m, v) = (strcol(1) eq s && strcol(2) eq m) ? v : NaN\n"
    "budget_row(s, v) = (strcol(1) eq s && strcol(2) eq 'twolevel' && strstrt(strcol(3), ' ') == 0) ? v : NaN\n";

// Errors on a log axis (shadow maps span 0.01-5 %), exact rows on a line of their own below the
// smallest error.
std::string pareto_script(const nlohmann::json& runs, const std::string& frame, const std::vector<std::string>& scenes, double exact_line) {
    struct Style {
        const char* method;
        const char* look;
    };
    const Style styles[] = {{"twolevel", "pt 7 ps 1.1 lc rgb '#8b1fa9'"},
                            {"uniform", "pt 5 ps 0.9 lc rgb '#1b9e77'"},
                            {"brute", "pt 9 ps 1.2 lc rgb '#d62728'"},
                            {"shadowmap", "pt 13 ps 1.0 lc rgb '#e69f00'"}};
    const int cols = static_cast<int>(std::min<std::size_t>(3, scenes.size()));
    const int rows = static_cast<int>((scenes.size() + 2) / 3);
    std::string gp = fmt::format(
        "set terminal pngcairo size {0},{1} noenhanced font ',10'\n"
        "set output 'pareto.png'\n"
        "set multiplot layout {2},{3} title 'Frame time against error (exact reference), {4}: every configuration "
        "and the Pareto front (none both faster and less wrong)'\n"
        "exact = {5:g}\n"
        "err(e) = e > 0 ? e : exact\n"
        "set logscale xy\n"
        "set xlabel 'frame ms (median)'\nset ylabel 'mismatched pixels (% of traced)'\n"
        "set yrange [exact / 2:*]\nset format y '%g'\nset ytics add ('exact' exact)\n"
        "set key top right font ',9' samplen 2\n",
        440 * cols, 380 * rows + 40, rows, cols, frame, exact_line);
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string& s = scenes[i];
        if (i == 1) gp += "unset key\n";  // one key, on the first panel (the teapot: every method)
        gp += fmt::format("set title '{}'\nplot ", s);
        for (const Style& st : styles)
            if (has_row(runs, s, st.method))
                gp += fmt::format("'results.csv' skip 1 using 7:(row('{0}', '{1}', err($14))) with points {2} title '{1}', \\\n  ", s,
                                  st.method, st.look);
        gp += fmt::format(
            "'pareto_front.csv' skip 1 using 4:(strcol(1) eq '{0}' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \\\n"
            "  '' skip 1 using 4:(strcol(1) eq '{0}' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left "
            "offset char 0.6,0.6 font ',7' notitle\n",
            s);
    }
    return gp + "unset multiplot\nunset logscale\nset yrange [*:*]\nset format y\nset ytics autofreq\nunset title\n";
}

std::string budget_script(const std::vector<std::string>& scenes) {
    std::string names;
    for (const std::string& s : scenes) names += (names.empty() ? "" : " ") + s;
    return fmt::format(
        "set terminal pngcairo size 900,760 noenhanced font ',10'\n"
        "set output 'budget.png'\n"
        "scenes = '{0}'\n"
        "set multiplot layout 2,1 title 'twolevel: frame time and GPU memory against the triangle budget'\n"
        "set logscale x 2\nset xrange [3:180]\nset xtics (4, 8, 16, 32, 64, 128)\n"
        "set key outside right font ',9'\n"
        "unset logscale y\nset ylabel 'frame ms (median)'\nunset xlabel\n"
        "plot for [i=1:words(scenes)] 'results.csv' skip 1 using 3:(budget_row(word(scenes, i), $7)) with linespoints pt 7 lc i "
        "title word(scenes, i)\n"
        "set logscale y\nset offsets 0, 0, graph 0.04, graph 0.04\nset ylabel 'GPU memory (MB)'\n"
        "set xlabel 'budget (most triangles per voxel)'\n"
        "plot for [i=1:words(scenes)] 'results.csv' skip 1 using 3:(budget_row(word(scenes, i), $6 / 1e6)) with linespoints "
        "pt 5 dt 2 lc i title word(scenes, i)\n"
        "unset multiplot\nunset logscale\nunset offsets\nunset xrange\nset xtics autofreq\n",
        names);
}

std::string peers_script() {
    return "set terminal pngcairo size 1000,560 noenhanced font ',10'\n"
           "set output 'peers.png'\n"
           "set title 'Shadow rays per second on the same rays (each scene: its twolevel frame at the default light)'\n"
           "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
           "set xlabel 'scene'\nset logscale y\nset ylabel 'Mrays/s (median)'\nset yrange [0.5:8000]\nset key inside top left font ',9'\n"
           "set xtics rotate by -20\n"
           "plot 'peers.csv' skip 1 using 2:xtic(1) title 'twolevel (GLSL)', '' skip 1 using 3 title 'bvh (GLSL)', "
           "'' skip 1 using 4 title 'uniform, best at <= memory (GLSL)', '' skip 1 using 5 title 'Embree rtcOccluded1', "
           "'' skip 1 using 6 title 'Embree packets'\n"
           "unset logscale\nunset yrange\nunset style\nset xtics norotate\n";
}

std::string scaling_script(const LogLogFit& fit) {
    return fmt::format(
        "set terminal pngcairo size 800,600 noenhanced font ',10'\n"
        "set output 'scaling.png'\n"
        "set title sprintf('Grid build time against triangles: log-log slope %.3f', {0})\n"
        "set xlabel 'triangles'\nset ylabel 'build seconds (median)'\n"
        "set logscale xy\nset key inside top left\n"
        "fit_line(x) = exp({1}) * x**{0}\n"
        "plot 'scaling.csv' skip 1 using 1:2 with points pt 7 ps 1.2 lc rgb '#8b1fa9' title 'grid build (budget 32)', \\\n"
        "  fit_line(x) with lines lc rgb 'black' dt 2 title sprintf('least-squares fit, slope %.3f', {0})\n",
        fit.slope, fit.intercept);
}

// `s` as one word for sh.
std::string shell_quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::vector<std::string> write_plots(const std::string& dir, const nlohmann::json& results) {
    const nlohmann::json runs = results.value("runs", nlohmann::json::array());
    const std::vector<std::string> scenes = scenes_of(runs);
    std::string gp = std::string("set datafile separator ','\nset grid\n") + kSelect;
    std::vector<std::string> pngs;
    if (results.value("checked", true) && !scenes.empty()) {
        std::vector<ErrorPoint> points;
        for (const auto& r : runs)
            points.push_back({r.at("scene").get<std::string>(), r.at("method").get<std::string>(), r.at("param").get<std::string>(),
                              r.at("frame_ms").get<double>(), r.at("mismatched_pct").get<double>()});
        std::ofstream csv(dir + "/pareto_front.csv");
        csv << "scene,method,param,frame_ms,mismatched_pct\n";
        for (const ErrorPoint& p : pareto_front(points))
            csv << fmt::format("{},{},{},{:.3f},{:.5f}\n", p.scene, p.method, p.param, p.frame_ms, p.mismatched_pct);
        // The "exact" line: one to two decades below the smallest error any configuration made.
        double smallest = 1.0;
        for (const ErrorPoint& p : points)
            if (p.mismatched_pct > 0) smallest = std::min(smallest, p.mismatched_pct);
        const int width = results.value("size", 0);
        const std::string frame = fmt::format("{}x{}", width, results.value("height", width));
        gp += pareto_script(runs, frame, scenes, std::pow(10.0, std::floor(std::log10(smallest)) - 1.0));
        pngs.push_back(dir + "/pareto.png");
    }
    std::vector<std::string> swept;
    for (const std::string& s : scenes)
        if (std::any_of(runs.begin(), runs.end(),
                        [&](const nlohmann::json& r) { return r.at("scene").get<std::string>() == s && is_budget_row(r); }))
            swept.push_back(s);
    if (!swept.empty()) {
        gp += budget_script(swept);
        pngs.push_back(dir + "/budget.png");
    }
    // The peers on the same rays (the Embree block's rows, where it ran with the BVH peer).
    const nlohmann::json embree = results.value("embree", nlohmann::json::array());
    if (std::any_of(embree.begin(), embree.end(), [](const nlohmann::json& e) { return e.contains("bvh_rays_per_s"); })) {
        std::ofstream csv(dir + "/peers.csv");
        csv << "scene,twolevel,bvh,uniform,embree_1,embree_packets\n";
        const auto m = [](const nlohmann::json& e, const char* k) {
            return e.contains(k) && e[k].is_number() ? fmt::format("{:.3f}", e[k].get<double>() * 1e-6) : std::string("0");
        };
        for (const auto& e : embree)
            if (e.contains("bvh_rays_per_s"))
                csv << fmt::format("{},{},{},{},{},{}\n", e["scene"].get<std::string>(), m(e, "gridshadow_rays_per_s"), m(e, "bvh_rays_per_s"),
                                   m(e, "uniform_rays_per_s"), m(e, "embree_rays_per_s"), m(e, "embree_packet_rays_per_s"));
        gp += peers_script();
        pngs.push_back(dir + "/peers.png");
    }
    std::vector<std::pair<double, double>> xy;
    const nlohmann::json scaling = results.value("preprocess_scaling", nlohmann::json::object());
    for (const auto& p : scaling.value("points", nlohmann::json::array()))
        xy.emplace_back(p.at("triangles").get<double>(), p.at("build_s").get<double>());
    if (const LogLogFit fit = loglog_fit(xy); fit.points >= 2) {
        gp += scaling_script(fit);
        pngs.push_back(dir + "/scaling.png");
    }
    std::ofstream(dir + "/plots.gp") << gp;
    if (pngs.empty() || std::system("command -v gnuplot >/dev/null 2>&1") != 0 ||
        std::system(("cd " + shell_quoted(dir) + " && gnuplot plots.gp").c_str()) != 0)
        return {};
    return pngs;
}

}  // namespace gridshadow::bench
