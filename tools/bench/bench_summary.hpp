#pragma once
// Markdown summary of a gridshadow-bench results.json: the tables and the targets, with verdicts.

#include <string>

#include <nlohmann/json.hpp>

namespace gridshadow::bench {

[[nodiscard]] std::string summarize_results(const nlohmann::json& results);

}  // namespace gridshadow::bench
