// core/atomic_write: a failed write leaves the old file byte-identical and no temporary, and
// says why; a FileSet lands whole or not at all; temporaries fit NAME_MAX whatever the target.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "support/folder_entries.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

std::string contentsOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using test_support::entriesOf;

// Runs `body` in a child process under a file-size limit of `limit` bytes (RLIMIT_FSIZE, as
// `ulimit -f` or `prlimit --fsize` set it); returns what the child wrote to its pipe: the
// error's text, or "no error".
template <typename Body> std::string underFileSizeLimit(rlim_t limit, Body body) {
    int out[2];
    EXPECT_EQ(::pipe(out), 0);
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(out[0]);
        const rlimit small{limit, limit};
        ::setrlimit(RLIMIT_FSIZE, &small);
        std::string said = "no error";
        try {
            body();
        } catch (const Error& e) {
            said = e.what();
        }
        if (::write(out[1], said.data(), said.size()) < 0) ::_exit(5);
        ::_exit(0);
    }
    ::close(out[1]);
    std::string said;
    char buffer[512];
    for (ssize_t n; (n = ::read(out[0], buffer, sizeof buffer)) > 0;)
        said.append(buffer, static_cast<std::size_t>(n));
    ::close(out[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
    return said;
}

TEST(AtomicWrite, AFileSizeLimitFailsTheWriteSaysWhyAndKeepsTheOldFile) {
    test::TempDir dir;
    writeFileAtomically(dir / "keep.png", std::string_view("the old, good file"));
    const std::string said = underFileSizeLimit(
        4096, [&] { writeFileAtomically(dir / "keep.png", std::string(100000, 'x')); });
    // The system's reason, not "Success" (errno read before the temporary is removed).
    EXPECT_EQ(said, (dir / "keep.png").string() + ": cannot write: File too large");
    EXPECT_EQ(contentsOf(dir / "keep.png"), "the old, good file");
    EXPECT_EQ(entriesOf(dir.path()), std::set<std::string>{"keep.png"});
}

TEST(AtomicWrite, AFileSetWhoseThirdFileFailsReplacesNone) {
    test::TempDir dir;
    for (const char* name : {"a.png", "b.png", "c.png"})
        writeFileAtomically(dir / name, std::string_view(name));
    // The first two fit under the limit, the third does not.
    const std::string said = underFileSizeLimit(4096, [&] {
        FileSet set;
        set.stage(dir / "a.png", std::string(100, 'a'));
        set.stage(dir / "b.png", std::string(100, 'b'));
        set.stage(dir / "c.png", std::string(100000, 'c'));
        set.commit();
    });
    EXPECT_EQ(said, (dir / "c.png").string() + ": cannot write: File too large");
    for (const char* name : {"a.png", "b.png", "c.png"})
        EXPECT_EQ(contentsOf(dir / name), name);
    EXPECT_EQ(entriesOf(dir.path()), (std::set<std::string>{"a.png", "b.png", "c.png"}));
    // A folder in the third file's place: refused before anything lands.
    std::filesystem::remove(dir / "c.png");
    std::filesystem::create_directory(dir / "c.png");
    FileSet set;
    set.stage(dir / "a.png", std::string_view("new a"));
    set.stage(dir / "b.png", std::string_view("new b"));
    EXPECT_THROW(set.stage(dir / "c.png", std::string_view("new c")), Error);
    set.commit(); // nothing left to commit: the failure discarded the set
    EXPECT_EQ(contentsOf(dir / "a.png"), "a.png");
    EXPECT_EQ(contentsOf(dir / "b.png"), "b.png");
    EXPECT_EQ(entriesOf(dir.path()), (std::set<std::string>{"a.png", "b.png", "c.png"}));
}

TEST(AtomicWrite, AFileSetLandsWhole) {
    test::TempDir dir;
    FileSet set;
    set.stage(dir / "x.csv", std::string_view("1,2"));
    set.stage(dir / "sub" / "y.json", std::string_view("{}"));
    EXPECT_FALSE(std::filesystem::exists(dir / "x.csv")); // nothing lands before commit
    set.commit();
    EXPECT_EQ(contentsOf(dir / "x.csv"), "1,2");
    EXPECT_EQ(contentsOf(dir / "sub" / "y.json"), "{}");
    EXPECT_EQ(entriesOf(dir.path()), (std::set<std::string>{"x.csv", "sub"}));
}

TEST(AtomicWrite, AnUncommittedSetLeavesNoTemporary) {
    test::TempDir dir;
    {
        FileSet set;
        set.stage(dir / "x.png", std::string_view("abc"));
    }
    EXPECT_TRUE(entriesOf(dir.path()).empty());
}

TEST(AtomicWrite, TemporariesOfTheLongestNamesFitNameMax) {
    test::TempDir dir;
    const std::string longest = std::string(251, 'n') + ".png"; // 255 bytes: NAME_MAX
    const std::string temporary = temporaryFileName(longest, 4194303, 4294967295u);
    EXPECT_LE(temporary.size(), 255u) << temporary;
    EXPECT_EQ(temporaryFileWriter(temporary, longest), 4194303);
    EXPECT_FALSE(temporaryFileWriter(temporary, std::string(250, 'n') + ".png")); // another target
    writeFileAtomically(dir / longest, std::string_view("long"));
    EXPECT_EQ(contentsOf(dir / longest), "long");
    // A dead writer's temporary of the long name is recognised and removed.
    pid_t dead = ::fork();
    if (dead == 0) ::_exit(0);
    ::waitpid(dead, nullptr, 0);
    std::ofstream(dir / temporaryFileName(longest, dead, 0)) << "stale";
    EXPECT_EQ(removeStaleTemporaries(dir / longest), 1);
    EXPECT_EQ(entriesOf(dir.path()), std::set<std::string>{longest});
}

} // namespace
} // namespace shadelab
