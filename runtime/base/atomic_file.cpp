#include "atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <fstream>

#include <fmt/format.h>

#include "error.hpp"

namespace gridshadow {

std::size_t remove_stale_temporaries(const std::filesystem::path& path) {
    const std::string prefix = path.filename().string() + ".tmp.";
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    std::error_code ec;
    std::filesystem::directory_iterator it(dir, ec), end;
    std::size_t removed = 0;
    for (; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!name.starts_with(prefix)) continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.empty() || digits.size() > 9 ||
            digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        const long pid = std::stol(digits);
        // ESRCH: no such process. EPERM means it exists (another user's): keep its file.
        if (pid <= 0 || pid == static_cast<long>(::getpid()) ||
            ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)
            continue;
        std::error_code rm;
        if (std::filesystem::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

void check_output_path(const std::filesystem::path& path) {
    const std::string target = path.string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(fmt::format("{}: is a directory", target));
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    const auto status = std::filesystem::status(dir, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw InputError(fmt::format("{}: the directory {} does not exist", target, dir.string()));
    if (!std::filesystem::is_directory(status))
        throw InputError(fmt::format("{}: {} is not a directory", target, dir.string()));
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw InputError(fmt::format("{}: cannot write into {}: {}", target, dir.string(),
                                     std::strerror(errno)));
}

void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
    remove_stale_temporaries(path);
    const std::string target = path.string();
    const std::string temp = fmt::format("{}.tmp.{}", target, static_cast<long>(::getpid()));
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError(fmt::format("{}: cannot create: {}", target, std::strerror(errno)));
    auto fail = [&](const char* what) {
        const int err = errno;
        ::close(fd);
        ::unlink(temp.c_str());
        throw InputError(fmt::format("{}: cannot {}: {}", target, what, std::strerror(err)));
    };
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("write");
        }
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) fail("sync");
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        throw InputError(fmt::format("{}: cannot close: {}", target, std::strerror(err)));
    }
    if (::rename(temp.c_str(), target.c_str()) != 0) {
        const int err = errno;
        ::unlink(temp.c_str());
        throw InputError(fmt::format("{}: cannot rename into place: {}", target, std::strerror(err)));
    }
}

std::vector<std::byte> read_file_bytes(const std::filesystem::path& path, std::size_t max_bytes) {
    const std::string name = path.string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(fmt::format("{}: is a directory", name));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) throw InputError(fmt::format("{}: cannot determine size", name));
    if (static_cast<std::size_t>(size) > max_bytes)
        throw InputError(fmt::format("{}: file is {} bytes, more than the limit of {}", name,
                                     static_cast<long long>(size), max_bytes));
    in.seekg(0, std::ios::beg);
    std::vector<std::byte> data(static_cast<std::size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(data.data()), size))
        throw InputError(fmt::format("{}: read failed", name));
    return data;
}

}  // namespace gridshadow
