#include "row_log.hpp"

#include <stdexcept>

namespace gridshadow::bench {

RowLog::RowLog(const std::string& path) {
    if (path.empty()) return;
    out_.open(path, std::ios::trunc);
    if (!out_) throw std::runtime_error(path + ": cannot write");
}

void RowLog::write(const std::string& kind, nlohmann::json row) {
    if (!out_.is_open()) return;
    row["kind"] = kind;
    out_ << row.dump() << "\n";
    out_.flush();
}

}  // namespace gridshadow::bench
