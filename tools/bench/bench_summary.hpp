#pragma once
// Markdown summary of a gridshadow-bench results.json: the tables and the targets, with verdicts.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gridshadow::bench {

[[nodiscard]] std::string summarize_results(const nlohmann::json& results);

/// The shadow map a frame of `ms` is compared with: of the shadowmap rows of `runs` (one scene's
/// rows of results.json) the least wrong one no slower than `ms` (of equally wrong ones the
/// fastest), the fastest one where none is
/// that fast; -1 without shadowmap rows. (The map of the closest frame time, the rule before, may
/// be far more wrong than a faster one a user would pick, or slower than the frame it is set
/// against.)
[[nodiscard]] int shadow_map_at_equal_time(const std::vector<nlohmann::json>& runs, double ms);

}  // namespace gridshadow::bench
