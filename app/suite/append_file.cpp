#include "suite/append_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "core/files.h"
#include "core/inside.h"

namespace shadelab::suite {

AppendFile::AppendFile(const std::filesystem::path& folder, const std::string& name,
                       bool truncateTo, std::size_t length)
    : path_(folder / name) {
    if (!truncateTo) removeLinkInside(folder, name);
    fd_ = ::open(path_.c_str(),
                 O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | (truncateTo ? 0 : O_TRUNC), 0644);
    if (fd_ < 0)
        throw Error("{}: cannot write: {}", path_.string(),
                    errno == ELOOP ? "it is a symbolic link" : std::strerror(errno));
    if (truncateTo && ::ftruncate(fd_, static_cast<off_t>(length)) != 0)
        throw Error("{}: cannot cut its unfinished last line: {}", path_.string(),
                    std::strerror(errno));
    if (::lseek(fd_, 0, SEEK_END) < 0)
        throw Error("{}: cannot seek: {}", path_.string(), std::strerror(errno));
}

AppendFile::~AppendFile() { ::close(fd_); }

void AppendFile::append(const std::string& line) {
    pending_ += line;
    flush();
}

void AppendFile::appendLater(const std::string& line) {
    pending_ += line;
    if (pending_.size() >= (1u << 20)) flush();
}

void AppendFile::flush() {
    if (pending_.empty()) return;
    if (const int error = writeAll(fd_, pending_.data(), pending_.size()); error != 0)
        throw Error("{}: cannot write: {}", path_.string(), std::strerror(error));
    pending_.clear();
    if (::fdatasync(fd_) != 0)
        throw Error("{}: cannot flush to disk: {}", path_.string(), std::strerror(errno));
}

} // namespace shadelab::suite
