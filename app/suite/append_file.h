#pragma once
// A file the run appends a line to per case, each line flushed to the disk before the next
// case is recorded: a stop at any moment leaves whole lines. Lines that cost nothing to redo
// (a skipped case's) wait for the next flush (flush()), so that a suite of a million skips is
// not a million syncs. The file is FOLDER/NAME, never a symbolic link's target: a link there
// is removed before a new file is made, and an existing file is opened with O_NOFOLLOW.
#include <cstddef>
#include <filesystem>
#include <string>

namespace shadelab::suite {

class AppendFile {
public:
    // `truncateTo`: an existing file, cut to `length` (its complete lines); otherwise a new one.
    AppendFile(const std::filesystem::path& folder, const std::string& name, bool truncateTo,
               std::size_t length);
    ~AppendFile();
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;

    void append(const std::string& line);
    // Kept until the next flush, or until enough waits to be worth a write.
    void appendLater(const std::string& line);
    void flush();

private:
    std::filesystem::path path_;
    int fd_ = -1;
    std::string pending_;
};

} // namespace shadelab::suite
