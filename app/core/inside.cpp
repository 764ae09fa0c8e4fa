#include "core/inside.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/files.h"

namespace shadelab {
namespace fs = std::filesystem;
namespace {

std::vector<std::string_view> partsOf(std::string_view relative) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (start <= relative.size()) {
        const std::size_t slash = std::min(relative.find('/', start), relative.size());
        parts.push_back(relative.substr(start, slash - start));
        start = slash + 1;
    }
    return parts;
}

// The folder the user named: followed, as anything the user names is.
Descriptor openFolder(const fs::path& folder, const std::string& what) {
    Descriptor fd(
        ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (fd.fd < 0)
        throw Error("{}: cannot open the folder {}: {}", what, folder.string(),
                    std::strerror(errno));
    return fd;
}

EntryKind kindOf(int parent, const std::string& name) {
    struct stat status {};
    if (::fstatat(parent, name.c_str(), &status, AT_SYMLINK_NOFOLLOW) != 0)
        return EntryKind::Missing;
    if (S_ISLNK(status.st_mode)) return EntryKind::Link;
    if (S_ISDIR(status.st_mode)) return EntryKind::Folder;
    if (S_ISREG(status.st_mode)) return EntryKind::RegularFile;
    return EntryKind::Other;
}

void requireInside(std::string_view relative, const std::string& what) {
    if (const std::string problem = insideProblem(relative); !problem.empty())
        throw Error("{}: '{}' {}", what, relative, problem);
}

// The descriptor of the folder holding RELATIVE's last part, every part before it opened with
// O_NOFOLLOW from its parent. Where a part is not a folder (or FOLDER does not exist), `stop`
// is its kind, `stoppedAt` the path walked so far (for the message), and `parent` is closed.
struct Walk {
    Descriptor parent{-1};
    std::string last;
    EntryKind stop = EntryKind::Folder; // Folder: every part before the last is one
    std::string stoppedAt;              // the relative path up to the part that is not a folder
};

Walk walkTo(const fs::path& folder, std::string_view relative, const std::string& what) {
    requireInside(relative, what);
    const std::vector<std::string_view> parts = partsOf(relative);
    Walk walk;
    walk.parent = Descriptor(
        ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (walk.parent.fd < 0 && errno == ENOENT) { // no folder, so nothing in it
        walk.stop = EntryKind::Missing;
        walk.stoppedAt = folder.string();
        return walk;
    }
    if (walk.parent.fd < 0)
        throw Error("{}: cannot open the folder {}: {}", what, folder.string(),
                    std::strerror(errno));
    std::string done;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        const std::string part(parts[i]);
        done += (done.empty() ? "" : "/") + part;
        Descriptor next(::openat(walk.parent.fd, part.c_str(),
                                 O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        if (next.fd < 0) {
            walk.stop = kindOf(walk.parent.fd, part);
            if (walk.stop == EntryKind::Folder) // there, but not to be opened
                throw Error("{}: cannot open {}: {}", what, done, std::strerror(errno));
            walk.stoppedAt = done;
            return walk;
        }
        walk.parent = std::move(next);
    }
    walk.last = std::string(parts.back());
    return walk;
}

std::string linkRefusal(const fs::path& folder, const std::string& at) {
    return fmt::format("{} is a symbolic link: shadelab follows no link inside {}", at,
                       folder.string());
}

} // namespace

std::string insideProblem(std::string_view relative) {
    if (relative.empty()) return "is empty";
    if (relative.find('\0') != std::string_view::npos) return "holds a NUL byte";
    if (relative.front() == '/') return "is absolute";
    for (std::string_view part : partsOf(relative)) {
        if (part == "..") return "leaves its folder (..)";
        if (part.empty() || part == ".")
            return "is not a plain relative path (an empty or '.' part)";
    }
    return "";
}

EntryKind entryInside(const fs::path& folder, std::string_view relative, const std::string& what) {
    Walk walk = walkTo(folder, relative, what);
    if (walk.stop == EntryKind::Missing) return EntryKind::Missing;
    if (walk.stop != EntryKind::Folder)
        return walk.stop == EntryKind::Link ? EntryKind::Link : EntryKind::Other;
    return kindOf(walk.parent.fd, walk.last);
}

std::optional<std::vector<std::uint8_t>> readFileInsideIfThere(const fs::path& folder,
                                                               std::string_view relative,
                                                               std::uintmax_t maxBytes,
                                                               const std::string& what) {
    Walk walk = walkTo(folder, relative, what);
    if (walk.stop == EntryKind::Link)
        throw Error("{}: {}", what, linkRefusal(folder, walk.stoppedAt));
    if (walk.stop == EntryKind::Missing) return std::nullopt;
    if (walk.stop != EntryKind::Folder) throw Error("{}: {} is not a folder", what, walk.stoppedAt);
    // The type first: opening a device or a FIFO has effects of its own.
    struct stat status {};
    if (::fstatat(walk.parent.fd, walk.last.c_str(), &status, AT_SYMLINK_NOFOLLOW) != 0) {
        if (errno == ENOENT) return std::nullopt;
        throw Error("{}: cannot read: {}", what, std::strerror(errno));
    }
    if (S_ISLNK(status.st_mode))
        throw Error("{}: {}", what, linkRefusal(folder, std::string(relative)));
    if (!S_ISREG(status.st_mode))
        throw Error("{}: is {}, not a regular file", what, describeFileType(folder / relative));
    const Descriptor file(::openat(walk.parent.fd, walk.last.c_str(),
                                   O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
    if (file.fd < 0) throw Error("{}: cannot open for reading: {}", what, std::strerror(errno));
    return readOpenFile(file.fd, maxBytes, what);
}

std::vector<std::uint8_t> readFileInside(const fs::path& folder, std::string_view relative,
                                         std::uintmax_t maxBytes, const std::string& what) {
    std::optional<std::vector<std::uint8_t>> bytes =
        readFileInsideIfThere(folder, relative, maxBytes, what);
    if (!bytes) throw Error("{}: no such file", what);
    return std::move(*bytes);
}

void makeFolderInside(const fs::path& folder, std::string_view relative, const std::string& what) {
    std::error_code ec;
    fs::create_directories(folder, ec); // the user's folder, as named
    if (ec) throw Error("{}: cannot make the folder {}: {}", what, folder.string(), ec.message());
    if (relative.empty() || relative == ".") return;
    requireInside(relative, what);
    Descriptor parent = openFolder(folder, what);
    std::string done;
    for (std::string_view view : partsOf(relative)) {
        const std::string part(view);
        done += (done.empty() ? "" : "/") + part;
        for (int attempt = 0;; ++attempt) {
            Descriptor next(
                ::openat(parent.fd, part.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
            if (next.fd >= 0) {
                parent = std::move(next);
                break;
            }
            const EntryKind kind = kindOf(parent.fd, part);
            if (attempt > 2 || (kind != EntryKind::Missing && kind != EntryKind::Link))
                throw Error("{}: cannot make the folder {}: {}", what, done,
                            kind == EntryKind::RegularFile || kind == EntryKind::Other
                                ? "a file is in its place"
                                : std::strerror(errno));
            // A link where a folder goes is the folder's to replace: it is never written through.
            if (kind == EntryKind::Link && ::unlinkat(parent.fd, part.c_str(), 0) != 0 &&
                errno != ENOENT)
                throw Error("{}: cannot remove the link {}: {}", what, done, std::strerror(errno));
            if (::mkdirat(parent.fd, part.c_str(), 0777) != 0 && errno != EEXIST)
                throw Error("{}: cannot make the folder {}: {}", what, done, std::strerror(errno));
        }
    }
}

bool removeLinkInside(const fs::path& folder, std::string_view name) {
    const std::string what = (folder / name).string();
    Walk walk = walkTo(folder, name, what);
    if (walk.stop != EntryKind::Folder || kindOf(walk.parent.fd, walk.last) != EntryKind::Link)
        return false;
    return ::unlinkat(walk.parent.fd, walk.last.c_str(), 0) == 0;
}

} // namespace shadelab
