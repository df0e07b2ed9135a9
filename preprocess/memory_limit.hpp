#pragma once
// Memory the preprocessor plans for before it allocates: an input or a grid too large for the
// machine is refused with both numbers and the option that raises the limit, never left to the
// out-of-memory killer.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace gridshadow {

inline constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

/// An input or a build that would need more memory than allowed. what() is one line without a
/// file prefix (the caller knows the input): "building the grid needs about N MiB (...), more
/// than the memory limit of M MiB (raise it with --max-memory)".
class MemoryLimitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The default limit, in bytes: half the physical memory, or half the cgroup's memory.max when
/// that is lower (so two such processes still fit). Computed once.
[[nodiscard]] std::uint64_t default_memory_limit();

/// "{what} needs about N MiB{detail}, more than the memory limit of M MiB (raise it with
/// --max-memory)", for messages.
[[nodiscard]] std::string memory_limit_message(const std::string& what, std::uint64_t needed,
                                               std::uint64_t limit, const std::string& detail = {});

/// Throws MemoryLimitError(memory_limit_message(...)) if `needed` > `limit`.
void check_memory_limit(const std::string& what, std::uint64_t needed, std::uint64_t limit,
                        const std::string& detail = {});

}  // namespace gridshadow
