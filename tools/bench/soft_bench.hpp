#pragma once
// gridshadow-bench --methods soft: an area light's soft shadows, frame time against samples per
// pixel and error against an exact reference, the tracer against PCSS (docs/performance.md,
// "Soft shadows"). Per scene: the hard shadow of the light's centre, then per N the traced frame
// and PCSS's, all three alternating in one rotation; the traced frames checked sample by sample
// (check_soft_dump); the visibility of both against the exact visibility of 4,096 samples (the
// CPU's, from the same origins) at a smaller frame.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_scenes.hpp"

namespace gridshadow::bench {

struct SoftBenchConfig {
    int size = 1024;          ///< the timed frames' side
    int error_size = 256;     ///< the frames the Monte-Carlo error is measured on
    int reference_samples = 4096;
    int repeat = 5;           ///< frames per renderer in the rotation (median)
    std::vector<int> samples{1, 4, 16, 64};
    bool check = true;        ///< the exact per-sample check of each traced frame
};

/// The sphere light of the bench: at the default light's place, its radius 5 % of the focus's
/// diagonal.
[[nodiscard]] Light bench_sphere_light(const BenchScene& s);

/// The rows of one scene (JSON objects: scene, method, samples, frame_ms, hard_ms, ratio, beam
/// shares, rmse, rmse_penumbra, worst, the check's counts).
[[nodiscard]] nlohmann::json soft_bench_scene(const BenchScene& s, const SoftBenchConfig& c);

/// Writes DIR/soft.csv and DIR/soft.gp, and runs gnuplot there where installed: the error
/// against the frame time per scene, twolevel and pcss. Returns the PNG written, or empty.
std::string write_soft_plot(const std::string& dir, const nlohmann::json& rows);

}  // namespace gridshadow::bench
