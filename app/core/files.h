#pragma once
// Reading files a stranger named. A path from a model file or the command line may name a
// FIFO (open blocks until a writer comes), a device, a folder or a file that grows while it is
// read: each is refused in one line before anything blocks or allocates.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shadelab {

// An open file descriptor, closed when its holder goes (-1 holds none). Moved, never copied, so
// one descriptor is closed once.
struct Descriptor {
    int fd = -1;
    explicit Descriptor(int value) : fd(value) {}
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    Descriptor(Descriptor&& other) noexcept : fd(other.fd) { other.fd = -1; }
    Descriptor& operator=(Descriptor&& other) noexcept {
        std::swap(fd, other.fd);
        return *this;
    }
    ~Descriptor();
};

// What a path names, in words for a message: "a regular file", "a folder", "a FIFO",
// "a character device", "a block device", "a socket", or "nothing" when it does not exist.
std::string describeFileType(const std::filesystem::path& path);

// Throws Error "WHAT: no such file" or "WHAT: is a FIFO, not a regular file" unless `path`
// (links followed) is a regular file.
void requireRegularFile(const std::filesystem::path& path, const std::string& what);

// The bytes of a regular file of at most `maxBytes`; throws Error naming `what` and the
// problem otherwise. The file is opened without blocking (a FIFO that appears after the check
// is still refused) and its type checked on the open descriptor.
std::vector<std::uint8_t> readRegularFile(const std::filesystem::path& path,
                                          std::uintmax_t maxBytes, const std::string& what);
// The bytes read as text, without a copy (they must outlive the view).
inline std::string_view textOf(const std::vector<std::uint8_t>& bytes) {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// The bytes of an open descriptor `fd` (not closed here): checked with fstat to be a regular
// file of at most `maxBytes`, then read whole (EINTR retried; a file that shrinks while read
// gives what is there). Throws Error naming `what`.
std::vector<std::uint8_t> readOpenFile(int fd, std::uintmax_t maxBytes, const std::string& what);

// Writes all `size` bytes of `data` to `fd`, a short write continued and EINTR retried.
// Returns 0, or the errno of the write that failed (one that wrote nothing counts as ENOSPC).
int writeAll(int fd, const void* data, std::size_t size);

} // namespace shadelab
