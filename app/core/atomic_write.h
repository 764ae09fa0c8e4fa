#pragma once
// Writing files so that a reader finds the old file or the new one, complete, and nothing else
// (docs/DESIGN.md, "Writing files"). Bytes go to a temporary in the target's folder; every
// write, the flush to disk (fsync) and the close are checked; only then is the temporary
// renamed over the target. On any failure the temporary is removed, the old file is left
// byte-identical, and Error names the file and the system's reason.
//
// A FileSet does the same for several files that belong together (render --mode all, the
// bench's outputs): every temporary is complete before the first rename, so a failure to
// write any of them replaces none.
//
// Interrupted: SIGINT, SIGTERM or SIGHUP (where the program left them at their default action)
// unlink the temporaries in flight, then the process dies of the signal as before. SIGKILL
// cannot be caught: its temporary stays until the next write of the same target, which first
// removes the temporaries of writers that no longer exist. SIGXFSZ is ignored (where it has
// its default action), so that a file-size limit is a write error to report, not a death.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

class FileSet {
public:
    FileSet() = default;
    FileSet(const FileSet&) = delete;
    FileSet& operator=(const FileSet&) = delete;
    ~FileSet(); // removes every temporary not committed

    // Writes `bytes` to a temporary for `path` and flushes it to disk; throws Error (and
    // removes every temporary of the set) on failure. Missing parent folders are created.
    void stage(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
    void stage(const std::filesystem::path& path, std::string_view bytes);
    // The same for FOLDER/RELATIVE, where FOLDER's contents may be a stranger's (a shard, --out):
    // RELATIVE must stay inside (core/inside.h), and the folders on the way below FOLDER are
    // made real folders (a symbolic link in a folder's place is replaced, never followed).
    void stageInside(const std::filesystem::path& folder, const std::filesystem::path& relative,
                     std::span<const std::uint8_t> bytes);
    void stageInside(const std::filesystem::path& folder, const std::filesystem::path& relative,
                     std::string_view bytes);

    // Renames every temporary over its target, in the order staged. A rename can still fail
    // (a target replaced by a folder since it was staged): Error says how many had landed.
    void commit();

    std::size_t size() const { return staged_.size(); }

private:
    struct Staged {
        std::filesystem::path target, temporary;
        int slot;
    };
    void discard();
    std::vector<Staged> staged_;
};

// Sets SIGXFSZ to be ignored where it still has its default action (a parent's choice is
// kept): past a file-size limit a write then fails with EFBIG, which is reported, instead of
// the kernel killing the process with the temporary in place. Every FileSet calls it; main()
// calls it first too, because Mesa's shader cache writes before shadelab does.
void ignoreFileSizeSignal();

// A FileSet of one.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);
void writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// A FileSet of one, staged inside FOLDER (FileSet::stageInside).
void writeFileInside(const std::filesystem::path& folder, const std::filesystem::path& relative,
                     std::span<const std::uint8_t> bytes);
void writeFileInside(const std::filesystem::path& folder, const std::filesystem::path& relative,
                     std::string_view bytes);

// The temporary for `target` (a file name): ".TARGET.PID.N.tmp", N counting the process's
// writes. A target too long for that within NAME_MAX (255 bytes) is shortened to its first
// 180 bytes, "~" and 16 hex digits of a hash of the whole name.
std::string temporaryFileName(const std::string& target, long pid, unsigned counter);

// The writer's PID if `name` is a temporary of `target` in that pattern, else nothing.
std::optional<long> temporaryFileWriter(const std::string& name, const std::string& target);

// Removes the temporaries of `path` (in its folder, matching the pattern exactly) whose writer
// process no longer exists; returns how many. A live writer's file, another target's and any
// other name are left alone. (A PID reused since is taken as alive: the file stays.)
int removeStaleTemporaries(const std::filesystem::path& path);

} // namespace shadelab
