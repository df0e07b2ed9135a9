#pragma once
// The statistics a user asks for first (docs/design.md §3), as JSON and as a short human summary.

#include <string>

#include <nlohmann/json.hpp>

#include "grid_builder.hpp"
#include "grid_stats.hpp"
#include "scene.hpp"

namespace gridshadow {

/// One JSON object; keys are an interface scripts rely on (see README, "Statistics").
[[nodiscard]] nlohmann::json build_stats_json(const LoadedScene& scene, const TwoLevelGrid& grid,
                                              const BuildReport& report, std::size_t file_bytes);

/// A few lines for people.
[[nodiscard]] std::string build_stats_text(const LoadedScene& scene, const TwoLevelGrid& grid,
                                           const BuildReport& report, std::size_t file_bytes);

}  // namespace gridshadow
