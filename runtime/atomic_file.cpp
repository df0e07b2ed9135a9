#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "error.hpp"

namespace gridshadow {

void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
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
