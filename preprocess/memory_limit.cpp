#include "memory_limit.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include <fmt/format.h>

namespace gridshadow {
namespace {

std::uint64_t physical_memory() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page_size <= 0) return std::uint64_t{8} << 30;  // unknown: assume 8 GiB
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
}

// cgroup v2 memory.max of this process ("max" or missing: no limit).
std::uint64_t cgroup_memory_max() {
    std::ifstream in("/sys/fs/cgroup/memory.max");
    std::string text;
    if (!(in >> text) || text == "max") return UINT64_MAX;
    try {
        return std::stoull(text);
    } catch (const std::exception&) {
        return UINT64_MAX;
    }
}

std::uint64_t mib_rounded_up(std::uint64_t bytes) { return (bytes + kMiB - 1) / kMiB; }

}  // namespace

std::uint64_t default_memory_limit() {
    static const std::uint64_t limit = std::min(physical_memory(), cgroup_memory_max()) / 2;
    return limit;
}

std::string memory_limit_message(const std::string& what, std::uint64_t needed, std::uint64_t limit,
                                 const std::string& detail) {
    return fmt::format("{} needs about {} MiB{}, more than the memory limit of {} MiB (raise it with "
                       "--max-memory)",
                       what, mib_rounded_up(needed), detail, limit / kMiB);
}

void check_memory_limit(const std::string& what, std::uint64_t needed, std::uint64_t limit,
                        const std::string& detail) {
    if (needed > limit) throw MemoryLimitError(memory_limit_message(what, needed, limit, detail));
}

}  // namespace gridshadow
