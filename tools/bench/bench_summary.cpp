#include "bench_summary.hpp"

#include <algorithm>
#include <limits>
#include <map>

#include <fmt/format.h>

namespace gridshadow::bench {

namespace {
// A figure that runs from before it was measured lack: formatted, or "—".
std::string optional_figure(const nlohmann::json& row, const char* key, double scale = 1.0, const char* unit = "") {
    return row.contains(key) && row[key].is_number() ? fmt::format("{:.2f}{}", row[key].get<double>() * scale, unit)
                                                     : std::string("—");
}
}  // namespace

int shadow_map_at_equal_time(const std::vector<nlohmann::json>& runs, double ms) {
    int best = -1, fastest = -1;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const nlohmann::json& x = runs[i];
        if (x["method"] != "shadowmap") continue;
        const double t = x["frame_ms"].get<double>(), e = x["mismatched_pct"].get<double>();
        if (fastest < 0 || t < runs[static_cast<std::size_t>(fastest)]["frame_ms"].get<double>()) fastest = static_cast<int>(i);
        if (t > ms) continue;
        // Of equally wrong maps the faster (the stadium's are all equally wrong).
        const double best_e = best < 0 ? 0.0 : runs[static_cast<std::size_t>(best)]["mismatched_pct"].get<double>();
        const double best_t = best < 0 ? 0.0 : runs[static_cast<std::size_t>(best)]["frame_ms"].get<double>();
        if (best < 0 || e < best_e || (e == best_e && t < best_t)) best = static_cast<int>(i);
    }
    return best >= 0 ? best : fastest;
}

std::string summarize_results(const nlohmann::json& r) {
    std::string md;
    const std::string threads = r["machine"]["lp_num_threads"].get<std::string>();
    md += fmt::format("Machine: {}{}, frames {}x{}, median of {} after a warm-up.\n\n",
                      r["machine"]["renderer"].get<std::string>(),
                      threads.empty() ? std::string() : fmt::format(" (`LP_NUM_THREADS={}`)", threads),
                      r["size"].get<int>(), r.value("height", r["size"].get<int>()), r["repeat"].get<int>());
    if (!r.value("checked", true))
        md += "**Errors not checked** (`--no-check`): the holes, acne and mismatched columns below were not measured.\n\n";
    std::map<std::string, std::vector<nlohmann::json>> by_scene;
    std::vector<std::string> order;
    for (const auto& run : r["runs"]) {
        const std::string s = run["scene"];
        if (!by_scene.count(s)) order.push_back(s);
        by_scene[s].push_back(run);
    }
    std::string targets;
    for (const std::string& s : order) {
        const auto& runs = by_scene[s];
        md += fmt::format("### {} ({} triangles)\n\n", s, runs.front()["triangles"].get<std::size_t>());
        md += "| method | param | frame ms | Mrays/s | GPU bytes | build s | holes | acne | ambiguous | walk / origin errors | mismatched % |\n"
              "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        const nlohmann::json* best_two = nullptr;
        const nlohmann::json* brute = nullptr;
        for (const auto& x : runs) {
            md += fmt::format("| {} | {} | {:.1f} | {:.2f} | {} | {:.3f} | {} | {} | {} | {} / {} | {:.4f} |\n",
                              x["method"].get<std::string>(), x["param"].get<std::string>(), x["frame_ms"].get<double>(),
                              x["rays_per_s"].get<double>() * 1e-6, x["gpu_bytes"].get<int64_t>(), x["build_s"].get<double>(),
                              x["holes"].get<std::size_t>(), x["acne"].get<std::size_t>(), x.value("ambiguous", std::size_t{0}),
                              x.value("walk_errors", std::size_t{0}), x.value("origin_errors", std::size_t{0}),
                              x["mismatched_pct"].get<double>());
            if (x["method"] == "twolevel" && (!best_two || x["frame_ms"].get<double>() < (*best_two)["frame_ms"].get<double>()))
                best_two = &x;
            if (x["method"] == "brute") brute = &x;
        }
        md += "\n";
        if (!best_two) continue;
        // Best uniform at equal or smaller memory than the best twolevel.
        const nlohmann::json* best_uni = nullptr;
        for (const auto& x : runs)
            if (x["method"] == "uniform" && x["gpu_bytes"].get<int64_t>() <= (*best_two)["gpu_bytes"].get<int64_t>() &&
                (!best_uni || x["frame_ms"].get<double>() < (*best_uni)["frame_ms"].get<double>()))
                best_uni = &x;
        const double two_ms = (*best_two)["frame_ms"].get<double>();
        targets += fmt::format("| {} | twolevel {} at {:.1f} ms | ", s, (*best_two)["param"].get<std::string>(), two_ms);
        targets += brute ? fmt::format("{:.0f}x | ", (*brute)["frame_ms"].get<double>() / two_ms) : std::string("— | ");
        targets += best_uni ? fmt::format("{:.2f}x (uniform {}) | ", (*best_uni)["frame_ms"].get<double>() / two_ms,
                                          (*best_uni)["param"].get<std::string>())
                            : std::string("no uniform fits its memory | ");
        const nlohmann::json* sm = nullptr;
        if (const int i = shadow_map_at_equal_time(runs, two_ms); i >= 0) sm = &runs[static_cast<std::size_t>(i)];
        targets += sm ? fmt::format("shadowmap {} at {:.1f} ms: {:.3f} % mismatched |\n", (*sm)["param"].get<std::string>(),
                                    (*sm)["frame_ms"].get<double>(), (*sm)["mismatched_pct"].get<double>())
                      : std::string("— |\n");
    }
    md += "### Targets\n\n| scene | fastest exact | speed-up over brute | speed-up over best uniform at <= memory | "
          "least wrong shadow map no slower (the fastest map where none is) |\n| --- | --- | ---: | ---: | --- |\n" + targets + "\n";
    md += "### twolevel against the best uniform grid at <= memory, side by side (both renderers alive, frames alternating)\n\n"
          "floor: the same frame with no shadow ray traced (G-buffer, pre-pass, shading), in the same rotation; "
          "bound = uniform / floor, the most any traversal could gain over that uniform grid here; tracing = "
          "(uniform - floor) / (twolevel - floor), the walks alone (— where a walk is within 5 % of its frame: noise).\n\n"
          "| scene | twolevel | uniform | twolevel ms | uniform ms | speed-up | floor ms | bound | tracing | twolevel bytes | uniform bytes | same shadow |\n"
          "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
    for (const auto& v : r.value("versus_uniform", nlohmann::json::array())) {
        md += fmt::format("| {} | {} | {}³ | {:.1f} | {:.1f} | {:.2f}x | {} | {} | {} | {} | {} | {} |\n", v["scene"].get<std::string>(),
                          v["twolevel"].get<std::string>(), v["uniform"].get<std::string>(), v["twolevel_ms"].get<double>(),
                          v["uniform_ms"].get<double>(), v["ratio"].get<double>(), optional_figure(v, "floor_ms"), optional_figure(v, "bound", 1.0, "x"),
                          optional_figure(v, "tracing_ratio", 1.0, "x"), v["twolevel_bytes"].get<int64_t>(),
                          v["uniform_bytes"].get<int64_t>(), v["same_shadow"].get<bool>() ? "yes" : "**no**");
    }
    md += "\n";
    if (const auto lib = r.value("library", nlohmann::json::array()); !lib.empty()) {
        md += "### The library's paths beside the tools' frame (twolevel, budget 32; all alive, frames alternating)\n\n"
              "embed: a caller's forward renderer, a depth pre-pass and one shading draw calling gs_shadow; mask: a "
              "caller's G-buffer draw of ids and depth, then ShadowMask. Each time covers the whole path, rasterization "
              "included; differ: pixels whose lit-or-not differs from the tools' frame (unknown: the include's pixels whose walk "
              "llvmpipe's loop cap cut, where its walks can be cut). From depth alone: the mask "
              "without ids, judged exactly against the true triangles (holes / acne / rays stopped by their own "
              "triangle, of the traced pixels).\n\n"
              "| scene | tools ms | embed ms | embed / tools | mask ms | mask / tools | embed differ | mask differ | from depth alone |\n"
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
        for (const auto& l : lib) {
            const bool embed = l.contains("embed_ms");
            const std::string depth = l.contains("depth_traced")
                                          ? fmt::format("{} / {} / {} of {}", l["depth_holes"].get<std::size_t>(),
                                                        l["depth_acne"].get<std::size_t>(), l["depth_self_hits"].get<std::size_t>(),
                                                        l["depth_traced"].get<std::size_t>())
                                          : std::string("—");
            md += fmt::format("| {} | {:.1f} | {} | {} | {:.1f} | {:.2f} | {} | {} | {} |\n", l["scene"].get<std::string>(),
                              l["tools_ms"].get<double>(), embed ? fmt::format("{:.1f}", l["embed_ms"].get<double>()) : "refused",
                              embed ? fmt::format("{:.2f}", l["embed_ratio"].get<double>()) : "—",
                              l["mask_ms"].get<double>(), l["mask_ratio"].get<double>(),
                              embed ? fmt::format("{}{}", l["embed_differ"].get<std::size_t>(),
                                                  l.value("embed_may_cut", false)
                                                      ? fmt::format(" ({} unknown)", l.value("embed_unknown", std::size_t{0}))
                                                      : std::string())
                                    : "—",
                              l["mask_differ"].get<std::size_t>(),
                              depth);
        }
        md += "\n";
    }
    md += "### Ablation (twolevel, budget 32): frame ms with one skip switched off\n\n| scene | switch | frame ms |\n| --- | --- | ---: |\n";
    for (const auto& a : r["ablation"])
        md += fmt::format("| {} | {} | {:.1f} |\n", a["scene"].get<std::string>(), a["param"].get<std::string>(), a["frame_ms"].get<double>());
    md += "\n### Embree 3 on the same shadow rays (the twolevel budget-32 frame's rays)\n\n"
          "no walk: the same GPU passes with the walk compiled out (reading the segments, the pre-pass, writing the "
          "answers), in the same rotation; bound = its rate / Embree's, the most any walk could reach here.\n\n"
          "cells / tests per ray (group): the most of any ray in its SIMD group of 8, which every lane of the group runs "
          "on llvmpipe.\n\n"
          "grid on the CPU: the same grid walked by the traversal's CPU mirror (scalar C++ that repeats the shader's "
          "arithmetic, not tuned for speed; all cores, in the same rotation), against Embree's BVH on the same cores.\n\n"
          "| scene | rays | gridshadow Mrays/s (GPU pass) | without pre-pass | Embree Mrays/s (all cores) | ratio | no walk Mrays/s | bound | grid on the CPU Mrays/s | its ratio | answers that differ (GPU; CPU) | cells / ray | tests / ray | cells / tests per ray (group) | grid build s | Embree BVH build s | build ratio |\n"
          "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const auto& e : r["embree"])
        md += fmt::format("| {} | {} | {:.2f} | {} | {:.2f} | {:.2f} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {} | {:.3f} | {:.3f} | {:.2f} |\n", e["scene"].get<std::string>(),
                          e["rays"].get<std::size_t>(), e["gridshadow_rays_per_s"].get<double>() * 1e-6,
                          e.value("prepass", false) ? fmt::format("{:.2f}", e["one_pass_rays_per_s"].get<double>() * 1e-6)
                                                    : std::string("(not used)"),
                          e["embree_rays_per_s"].get<double>() * 1e-6, e["ratio"].get<double>(),
                          optional_figure(e, "floor_rays_per_s", 1e-6), optional_figure(e, "bound"),
                          optional_figure(e, "cpu_mirror_rays_per_s", 1e-6), optional_figure(e, "cpu_mirror_ratio"),
                          e.contains("cpu_mirror_answers_differ")
                              ? fmt::format("{}; {}", e["answers_differ"].get<std::size_t>(), e["cpu_mirror_answers_differ"].get<std::size_t>())
                              : fmt::format("{}", e["answers_differ"].get<std::size_t>()),
                          e.value("cells_per_ray", 0.0), e.value("tests_per_ray", 0.0),
                          e.contains("group_cells_per_ray")
                              ? optional_figure(e, "group_cells_per_ray") + " / " + optional_figure(e, "group_tests_per_ray")
                              : std::string("—"),
                          e["gridshadow_build_s"].get<double>(), e["embree_build_s"].get<double>(), e["build_ratio"].get<double>());
    bool any_peers = false;
    for (const auto& e : r["embree"]) any_peers = any_peers || e.contains("bvh_rays_per_s");
    if (any_peers) {
        md += "\n### The peers side by side, on the same rays\n\n"
              "Each scene's rays are its twolevel frame's (budget 32), in 4x4 screen tiles, traced in one rotation: the "
              "two-level grid, the BVH peer (Method::bvh) and the fastest uniform grid of the sweep at no more GPU memory "
              "in the same GLSL segment pass on llvmpipe; Embree 3 one ray at a time and in coherent packets (the faster "
              "of 8 and 16 wide) on the same number of threads. Frame ms from the sweep's rows; bytes on the GPU; build "
              "seconds (median of the rotation's builds for the grid, the BVH and Embree's own BVH).\n\n"
              "| scene | rays | twolevel Mrays/s | bvh | uniform (N) | Embree 1 ray | Embree packets (width) | threads | twolevel / bvh | twolevel / Embree packets | frame ms twolevel / bvh / uniform | GPU MB twolevel / bvh / uniform | build s grid / bvh / Embree | grid cells / tests per ray (group) | bvh nodes / tests per ray (group) | answers that differ |\n"
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        const auto num = [](const nlohmann::json& v, double scale, const char* f) {
            return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>() * scale) : std::string("—");
        };
        for (const auto& e : r["embree"]) {
            if (!e.contains("bvh_rays_per_s")) continue;
            const double two = e["gridshadow_rays_per_s"].get<double>(), bvh = e["bvh_rays_per_s"].get<double>();
            const double packets = e["embree_packet_rays_per_s"].get<double>();
            const nlohmann::json& fm = e["frame_ms"];
            const nlohmann::json& gb = e["gpu_bytes"];
            md += fmt::format(
                "| {} | {} | {:.2f} | {:.2f} | {} | {:.2f} | {:.2f} ({}) | {} | {:.2f} | {:.2f} | {} / {} / {} | {} / {} / {} | {:.3f} / {:.3f} / {:.4f} | "
                "{:.2f} / {:.2f} ({:.2f} / {:.2f}) | {:.2f} / {:.2f} ({:.2f} / {:.2f}) | {} |\n",
                e["scene"].get<std::string>(), e["rays"].get<std::size_t>(), two * 1e-6, bvh * 1e-6,
                e["uniform"].is_string() ? fmt::format("{:.2f} ({})", e["uniform_rays_per_s"].get<double>() * 1e-6, e["uniform"].get<std::string>())
                                         : std::string("— (none swept fits)"),
                e["embree_rays_per_s"].get<double>() * 1e-6, packets * 1e-6, e["embree_packet_width"].get<int>(),
                e["embree_threads"].get<int>(), two / bvh, two / packets, num(fm["twolevel"], 1.0, "{:.1f}"), num(fm["bvh"], 1.0, "{:.1f}"),
                num(fm["uniform"], 1.0, "{:.1f}"), num(gb["twolevel"], 1e-6, "{:.2f}"), num(gb["bvh"], 1e-6, "{:.2f}"),
                num(gb["uniform"], 1e-6, "{:.2f}"), e["gridshadow_build_s"].get<double>(), e["bvh_build_s"].get<double>(),
                e["embree_build_s"].get<double>(), e["cells_per_ray"].get<double>(), e["tests_per_ray"].get<double>(),
                e["group_cells_per_ray"].get<double>(), e["group_tests_per_ray"].get<double>(), e["bvh_nodes_per_ray"].get<double>(),
                e["bvh_tests_per_ray"].get<double>(), e["bvh_group_nodes_per_ray"].get<double>(), e["bvh_group_tests_per_ray"].get<double>(),
                e["peers_answers_differ"].get<std::size_t>());
        }
    }
    bool any_model = false;
    for (const auto& e : r["embree"]) any_model = any_model || (e.contains("simd_model") && e["simd_model"].is_object());
    if (any_model) {
        md += "\n### Loop passes per SIMD group on the same rays (simd_model.hpp)\n\n"
              "The walk replayed from the CPU mirror into traverse.glsl's loops, per group of 8 rays that walks (the "
              "pre-pass keeps the others out): passes run in lockstep, each loop as long as its costliest lane and at "
              "least once per entry (a while loop one pass more where its condition ends it), and in parentheses the "
              "most passes one lane of the group needs by itself.\n\n"
              "| scene | groups that walk | coarse cells / fine cells per walking ray | coarse steps | empty-coarse loop | lists | triangle loop | fine walk |\n"
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        for (const auto& e : r["embree"]) {
            if (!e.contains("simd_model") || !e["simd_model"].is_object()) continue;
            const auto& m = e["simd_model"];
            const auto cell = [&](const char* k) {
                return fmt::format("{:.2f} ({:.2f})", m["lockstep"][k].get<double>(), m["costliest_alone"][k].get<double>());
            };
            md += fmt::format("| {} | {} | {:.2f} / {:.2f} | {} | {} | {} | {} | {} |\n", e["scene"].get<std::string>(),
                              m["groups"].get<std::size_t>(), m["coarse_cells_per_ray"].get<double>(), m["fine_cells_per_ray"].get<double>(),
                              cell("coarse"), cell("skip"), cell("lists"), cell("tests"), cell("fine"));
        }
    }
    bool any_bvh_model = false;
    for (const auto& e : r["embree"]) any_bvh_model = any_bvh_model || e.contains("bvh_simd_model");
    if (any_bvh_model) {
        md += "\n### The BVH peer's loop passes per SIMD group on the same rays (simd_model.hpp)\n\n"
              "bvh_traverse.glsl's node loop and leaf-test loop replayed from its CPU mirror per group of 8 rays that "
              "walks, in lockstep (in parentheses the most one lane of the group needs by itself); beside them the "
              "grid's coarse, fine and triangle loops of the table above.\n\n"
              "| scene | groups that walk | BVH node loop | BVH leaf-test loop | grid coarse + fine steps | grid triangle loop |\n"
              "| --- | ---: | ---: | ---: | ---: | ---: |\n";
        for (const auto& e : r["embree"]) {
            if (!e.contains("bvh_simd_model")) continue;
            const auto& b = e["bvh_simd_model"];
            const auto pair = [](const nlohmann::json& m, const char* k) {
                return fmt::format("{:.2f} ({:.2f})", m["lockstep"][k].get<double>(), m["costliest_alone"][k].get<double>());
            };
            std::string grid_steps = "—", grid_tests = "—";
            if (e.contains("simd_model") && e["simd_model"].is_object()) {
                const auto& g = e["simd_model"];
                grid_steps = fmt::format("{:.2f}", g["lockstep"]["coarse"].get<double>() + g["lockstep"]["skip"].get<double>() +
                                                       g["lockstep"]["fine"].get<double>());
                grid_tests = fmt::format("{:.2f}", g["lockstep"]["tests"].get<double>());
            }
            md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", e["scene"].get<std::string>(), b["groups"].get<std::size_t>(),
                              pair(b, "nodes"), pair(b, "tests"), grid_steps, grid_tests);
        }
    }
    md += fmt::format("\n### Preprocess scaling (log-log slope {:.3f})\n\n| triangles | grid build s |\n| ---: | ---: |\n",
                      r["preprocess_scaling"]["loglog_slope"].get<double>());
    for (const auto& p : r["preprocess_scaling"]["points"])
        md += fmt::format("| {} | {:.4f} |\n", p["triangles"].get<std::size_t>(), p["build_s"].get<double>());
    return md;
}

}  // namespace gridshadow::bench
