#include "core/files.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace shadelab {
namespace {

const char* typeName(mode_t mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

[[noreturn]] void refuseType(mode_t mode, const std::string& what) {
    throw Error("{}: is {}, not a regular file", what, typeName(mode));
}

} // namespace

Descriptor::~Descriptor() {
    if (fd >= 0) ::close(fd);
}

std::string describeFileType(const std::filesystem::path& path) {
    struct stat status {};
    if (::stat(path.c_str(), &status) != 0)
        return errno == ENOENT ? "nothing" : std::strerror(errno);
    return typeName(status.st_mode);
}

void requireRegularFile(const std::filesystem::path& path, const std::string& what) {
    struct stat status {};
    if (::stat(path.c_str(), &status) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) throw Error("{}: no such file", what);
        throw Error("{}: cannot read: {}", what, std::strerror(errno));
    }
    if (!S_ISREG(status.st_mode)) refuseType(status.st_mode, what);
}

std::vector<std::uint8_t> readRegularFile(const std::filesystem::path& path,
                                          std::uintmax_t maxBytes, const std::string& what) {
    // stat() first: opening some devices has effects of its own, even without reading.
    requireRegularFile(path, what);
    const Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
    if (file.fd < 0) throw Error("{}: cannot open for reading: {}", what, std::strerror(errno));
    return readOpenFile(file.fd, maxBytes, what);
}

std::vector<std::uint8_t> readOpenFile(int fd, std::uintmax_t maxBytes, const std::string& what) {
    struct stat status {};
    if (::fstat(fd, &status) != 0) throw Error("{}: cannot read: {}", what, std::strerror(errno));
    if (!S_ISREG(status.st_mode)) refuseType(status.st_mode, what); // replaced since it was checked
    const auto size = static_cast<std::uintmax_t>(status.st_size);
    if (size > maxBytes)
        throw Error("{}: {} bytes is more than shadelab's limit of {}", what, size, maxBytes);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw Error("{}: cannot read: {}", what, std::strerror(errno));
        if (n == 0) break; // shrank while read: what is there
        done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
    return bytes;
}

int writeAll(int fd, const void* data, std::size_t size) {
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, bytes + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return errno; // read before anything else can set it
        if (n == 0) return ENOSPC;
        done += static_cast<std::size_t>(n);
    }
    return 0;
}

} // namespace shadelab
