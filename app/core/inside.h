#pragma once
// Files inside a folder whose contents a stranger wrote: a suite run's shard, a bench shard, an
// --exact-dir, a goldens folder, the --out folder a merge request's job may have prepared. The
// folder itself is the user's (named on the command line, or the suite's own), and is followed
// wherever it leads; below it, shadelab follows no symbolic link at all: each part of a path is
// opened with openat(O_NOFOLLOW) from its parent's descriptor, so a link to /etc, or a name
// with "..", cannot make a read or a write land outside (docs/hostile.md, "Folders from
// strangers").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

// "" when `relative` names a place inside a folder: not empty, not absolute, every part a name
// (not "", "." or ".."), no NUL byte. Otherwise why not, in words for a message ("is absolute",
// "leaves its folder (..)").
std::string insideProblem(std::string_view relative);

enum class EntryKind { Missing, RegularFile, Folder, Link, Other };

// What FOLDER/RELATIVE is, found without following a link below FOLDER: a link on the way or
// at the end is Link. Throws Error naming `what` for a `relative` that is not inside (above)
// or a folder that cannot be opened.
EntryKind entryInside(const std::filesystem::path& folder, std::string_view relative,
                      const std::string& what);

// The bytes of the regular file FOLDER/RELATIVE of at most `maxBytes`. Throws Error "WHAT: ..."
// naming the problem: a `relative` that is not inside, a part that is a symbolic link, missing,
// not a folder, a last part that is not a regular file (a FIFO is refused before anything opens
// it), a file larger than `maxBytes`.
std::vector<std::uint8_t> readFileInside(const std::filesystem::path& folder,
                                         std::string_view relative, std::uintmax_t maxBytes,
                                         const std::string& what);
// The same, or nothing where FOLDER/RELATIVE does not exist (every other problem still throws).
std::optional<std::vector<std::uint8_t>> readFileInsideIfThere(const std::filesystem::path& folder,
                                                               std::string_view relative,
                                                               std::uintmax_t maxBytes,
                                                               const std::string& what);

// Makes FOLDER/RELATIVE a folder whose every part below FOLDER is a real folder: a missing part
// is made, and a symbolic link where a folder must go is removed and a folder made in its place
// (the link lies inside the folder being written, and is not followed). FOLDER itself is made
// if missing. Throws Error naming `what` when a part is a file or cannot be made.
void makeFolderInside(const std::filesystem::path& folder, std::string_view relative,
                      const std::string& what);

// Removes FOLDER/NAME if it is a symbolic link (dangling or not), so that a file then created
// there with O_CREAT is a new file in FOLDER, not the link's target. Returns whether it did.
bool removeLinkInside(const std::filesystem::path& folder, std::string_view name);

} // namespace shadelab
