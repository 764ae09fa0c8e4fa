#include "core/atomic_write.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <set>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"
#include "core/files.h"
#include "core/inside.h"

namespace shadelab {
namespace fs = std::filesystem;
namespace {

// --- temporaries a signal would leave behind ------------------------------------------------
// A write in flight registers its temporary's path here, preformatted, so that a handler for
// SIGINT, SIGTERM or SIGHUP can unlink it with nothing but async-signal-safe calls (an atomic
// load, unlink) before the process dies of the signal as it would have without the handler.
struct InFlight {
    std::atomic<int> state{0}; // 0 free, 1 being filled, 2 armed (path holds a temporary)
    char path[4096];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads these");
constexpr int kSlots = 64; // temporaries beyond this at once go without the signal cleanup
InFlight gInFlight[kSlots];
constexpr int kCleanedSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTemporariesAndDie(int signalNumber) {
    for (InFlight& slot : gInFlight)
        if (slot.state.load() == 2) ::unlink(slot.path);
    // Die of the same signal, with its default action (it is blocked while the handler runs,
    // so it arrives on return).
    std::signal(signalNumber, SIG_DFL);
    std::raise(signalNumber);
}

bool hasDefaultAction(int signalNumber) {
    struct sigaction current {};
    return ::sigaction(signalNumber, nullptr, &current) == 0 && current.sa_handler == SIG_DFL &&
           !(current.sa_flags & SA_SIGINFO);
}

// Installed once, only where the signal still has its default action: a program's own handler
// is left alone, and so is an ignored signal (nohup, a background job's SIGINT).
void installSignalCleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int signalNumber : kCleanedSignals) {
            if (!hasDefaultAction(signalNumber)) continue;
            struct sigaction cleanup {};
            cleanup.sa_handler = removeTemporariesAndDie;
            sigemptyset(&cleanup.sa_mask);
            for (int other : kCleanedSignals)
                sigaddset(&cleanup.sa_mask, other);
            cleanup.sa_flags = SA_RESTART;
            ::sigaction(signalNumber, &cleanup, nullptr);
        }
    });
    ignoreFileSizeSignal();
}

// Registers `temporary` for the signal handler; -1 when every slot is taken or the path is too
// long (the write then goes on without the signal cleanup).
int armTemporary(const std::string& temporary) {
    if (temporary.size() >= sizeof(InFlight::path)) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (!gInFlight[i].state.compare_exchange_strong(expected, 1)) continue;
        std::memcpy(gInFlight[i].path, temporary.c_str(), temporary.size() + 1);
        gInFlight[i].state.store(2); // the path is complete before the handler may read it
        return i;
    }
    return -1;
}

void disarmTemporary(int slot) {
    if (slot >= 0) gInFlight[slot].state.store(0);
}

bool allDigits(std::string_view text) {
    return !text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos;
}

// The target's part of its temporaries' names: the name itself, or, when ".NAME.PID.N.tmp"
// could exceed NAME_MAX (255 bytes: 1 + name + 1 + 10 + 1 + 10 + 4), a prefix and a hash.
constexpr std::size_t kLongestStem = 200;
std::string temporaryStem(const std::string& target) {
    if (target.size() <= kLongestStem) return target;
    std::uint64_t hash = 14695981039346656037ull; // FNV-1a
    for (unsigned char c : target)
        hash = (hash ^ c) * 1099511628211ull;
    return fmt::format("{}~{:016x}", target.substr(0, 180), hash);
}

std::string systemError(int error) { return std::strerror(error); }

// Writes all of `bytes` to a new file `temporary`, flushed to disk and closed; on failure
// removes it and returns the system's reason.
std::optional<std::string> writeNewFile(const fs::path& temporary,
                                        std::span<const std::uint8_t> bytes) {
    const int fd =
        ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) return systemError(errno);
    std::optional<std::string> problem;
    if (const int error = writeAll(fd, bytes.data(), bytes.size()); error != 0)
        problem = systemError(error);
    // A filesystem may report a full disk only here (delayed allocation, NFS).
    if (!problem && ::fsync(fd) != 0) problem = systemError(errno);
    if (::close(fd) != 0 && !problem) problem = systemError(errno);
    if (problem) ::unlink(temporary.c_str());
    return problem;
}

void syncFolder(const fs::path& folder) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd); // best effort: the rename is done; this only makes it durable sooner
    ::close(fd);
}

} // namespace

void ignoreFileSizeSignal() {
    if (hasDefaultAction(SIGXFSZ)) std::signal(SIGXFSZ, SIG_IGN);
}

std::string temporaryFileName(const std::string& target, long pid, unsigned counter) {
    return fmt::format(".{}.{}.{}.tmp", temporaryStem(target), pid, counter);
}

std::optional<long> temporaryFileWriter(const std::string& name, const std::string& target) {
    // .STEM.PID.N.tmp, read from the end: STEM may hold dots itself.
    std::string_view rest = name;
    if (!rest.starts_with('.') || !rest.ends_with(".tmp")) return std::nullopt;
    rest.remove_prefix(1);
    rest.remove_suffix(4);
    const auto counterDot = rest.rfind('.');
    if (counterDot == std::string_view::npos || !allDigits(rest.substr(counterDot + 1)))
        return std::nullopt;
    rest = rest.substr(0, counterDot);
    const auto pidDot = rest.rfind('.');
    if (pidDot == std::string_view::npos || rest.substr(0, pidDot) != temporaryStem(target))
        return std::nullopt;
    const std::string_view pid = rest.substr(pidDot + 1);
    if (!allDigits(pid) || pid.size() > 9) return std::nullopt; // Linux PIDs are below 2^22
    return std::stol(std::string(pid));
}

int removeStaleTemporaries(const fs::path& path) {
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string target = path.filename().string();
    int removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
        const std::optional<long> writer =
            temporaryFileWriter(it->path().filename().string(), target);
        if (!writer || *writer == ::getpid() || *writer <= 0) continue;
        // Only a writer that no longer exists: EPERM means alive under another user.
        if (::kill(static_cast<pid_t>(*writer), 0) == 0 || errno != ESRCH) continue;
        std::error_code removeError;
        if (fs::remove(it->path(), removeError)) ++removed;
    }
    return removed;
}

FileSet::~FileSet() { discard(); }

void FileSet::discard() {
    for (const Staged& s : staged_) {
        ::unlink(s.temporary.c_str());
        disarmTemporary(s.slot);
    }
    staged_.clear();
}

void FileSet::stage(const fs::path& path, std::string_view bytes) {
    stage(path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                              bytes.size()));
}

void FileSet::stage(const fs::path& path, std::span<const std::uint8_t> bytes) {
    const auto fail = [&](const std::string& problem) {
        discard(); // none of the set lands
        throw Error("{}: cannot write: {}", path.string(), problem);
    };
    if (path.filename().empty()) fail("names a folder, not a file");
    std::error_code ec;
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec) fail(fmt::format("cannot create folder {}: {}", parent.string(), ec.message()));
    // A folder in the target's place would fail the rename after other files of the set landed.
    // (A symbolic link there is not followed: the rename replaces the link itself.)
    if (fs::is_directory(fs::symlink_status(path, ec))) fail("it is a folder");
    for (const Staged& s : staged_)
        if (s.target == path) fail("named twice in one set of files");

    // What a writer killed by SIGKILL (or a power cut) left behind for this target.
    removeStaleTemporaries(path);
    installSignalCleanup();
    // Unique per process and call, in the target's folder so rename() cannot cross devices.
    static std::atomic<unsigned> counter{0};
    const fs::path temporary =
        parent / temporaryFileName(path.filename().string(), ::getpid(), counter++);
    const int slot = armTemporary(temporary.string()); // before the file exists
    staged_.push_back({path, temporary, slot});
    if (std::optional<std::string> problem = writeNewFile(temporary, bytes)) fail(*problem);
}

void FileSet::stageInside(const fs::path& folder, const fs::path& relative,
                          std::span<const std::uint8_t> bytes) {
    const std::string what = (folder / relative).string();
    if (const std::string problem = insideProblem(relative.string()); !problem.empty()) {
        discard();
        throw Error("{}: cannot write: '{}' {}", what, relative.string(), problem);
    }
    try {
        makeFolderInside(folder, relative.parent_path().string(), what + ": cannot write");
    } catch (const Error&) {
        discard();
        throw;
    }
    stage(folder / relative, bytes);
}

void FileSet::stageInside(const fs::path& folder, const fs::path& relative,
                          std::string_view bytes) {
    stageInside(folder, relative,
                std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                              bytes.size()));
}

void FileSet::commit() {
    std::set<fs::path> folders;
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        const Staged& s = staged_[i];
        if (::rename(s.temporary.c_str(), s.target.c_str()) != 0) {
            const std::string problem = systemError(errno);
            const std::size_t landed = i;
            const fs::path target = s.target;
            staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
            discard();
            throw Error(
                "{}: cannot write: {}{}", target.string(), problem,
                landed ? fmt::format(" ({} file(s) written before it were replaced)", landed) : "");
        }
        disarmTemporary(s.slot);
        folders.insert(s.target.has_parent_path() ? s.target.parent_path() : fs::path("."));
    }
    staged_.clear();
    for (const fs::path& folder : folders)
        syncFolder(folder);
}

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
    writeFileAtomically(
        path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                            bytes.size()));
}

void writeFileAtomically(const fs::path& path, std::span<const std::uint8_t> bytes) {
    FileSet set;
    set.stage(path, bytes);
    set.commit();
}

void writeFileInside(const fs::path& folder, const fs::path& relative,
                     std::span<const std::uint8_t> bytes) {
    FileSet set;
    set.stageInside(folder, relative, bytes);
    set.commit();
}

void writeFileInside(const fs::path& folder, const fs::path& relative, std::string_view bytes) {
    writeFileInside(folder, relative,
                    std::span<const std::uint8_t>(
                        reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

} // namespace shadelab
