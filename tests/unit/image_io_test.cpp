// PNG writing: round trip, and nothing half-written or lost when writing fails (the bytes
// against OpenImageIO's writer: png_bytes_test.cpp).
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_io.h"
#include "support/folder_entries.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

TEST(ImageIo, PngRoundTripIsExact) {
    test::TempDir dir;
    Image image(3, 2, {10, 20, 30, 255});
    image.set(2, 1, {255, 0, 128, 7});
    writePng(dir / "sub" / "a.png", image); // creates the missing folder
    EXPECT_EQ(readImage(dir / "sub" / "a.png"), image);
}

TEST(ImageIo, AFailedWriteLeavesTheExistingFileAndNoTemporary) {
    test::TempDir dir;
    const Image before(2, 2, {1, 2, 3, 255});
    writePng(dir / "keep.png", before);
    // An empty image cannot be written: the old file must survive untouched.
    EXPECT_THROW(writePng(dir / "keep.png", Image()), Error);
    EXPECT_EQ(readImage(dir / "keep.png"), before);
    // A target that is a folder: the rename fails, the temporary is cleaned up.
    std::filesystem::create_directory(dir / "folder.png");
    EXPECT_THROW(writePng(dir / "folder.png", before), Error);
    int entries = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
        ++entries;
    EXPECT_EQ(entries, 2); // keep.png and folder.png, no .tmp left behind
}

using test_support::entriesOf;

// A PID that belonged to a process which has exited and been reaped.
pid_t deadPid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    return child;
}

TEST(ImageIo, TemporaryNamesAreRecognisedExactly) {
    EXPECT_EQ(temporaryFileName("a.png", 123, 4), ".a.png.123.4.tmp");
    EXPECT_EQ(temporaryFileWriter(".a.png.123.4.tmp", "a.png"), 123);
    EXPECT_EQ(temporaryFileWriter(".x.y.png.7.0.tmp", "x.y.png"), 7); // dots in the target
    for (const char* other :
         {"a.png.123.4.tmp", ".a.png.123.4.tm", ".a.png.123.tmp", ".a.png.12x.4.tmp",
          ".a.png..4.tmp", ".a.png.123..tmp", ".b.png.123.4.tmp", ".aa.png.123.4.tmp",
          ".a.png.123.4.5.tmp", "a.png", ".a.png.1234567890.0.tmp"})
        EXPECT_FALSE(temporaryFileWriter(other, "a.png")) << other;
}

// SIGKILL cannot be caught, so its temporary stays; the next write of the same target removes
// it, and nothing else: not a live writer's, not another target's, not a look-alike name.
TEST(ImageIo, StaleTemporariesOfDeadWritersAreRemovedByTheNextWrite) {
    test::TempDir dir;
    const pid_t dead = deadPid();
    const pid_t alive = ::fork(); // a writer still at work
    if (alive == 0) {
        ::pause();
        ::_exit(0);
    }
    const std::string stale = temporaryFileName("a.png", dead, 0);
    const std::string live = temporaryFileName("a.png", alive, 0);
    const std::string otherTarget = temporaryFileName("b.png", dead, 0);
    const std::string lookAlike = "." + std::string("a.png.") + std::to_string(dead) + ".x.tmp";
    const std::string parentWriter = temporaryFileName("a.png", ::getppid(), 3);
    for (const std::string& name : {stale, live, otherTarget, lookAlike, parentWriter})
        std::ofstream(dir / name) << "half a PNG";

    const Image image(2, 2, {1, 2, 3, 255});
    writePng(dir / "a.png", image);
    EXPECT_EQ(readImage(dir / "a.png"), image);
    const std::set<std::string> expected{"a.png", live, otherTarget, lookAlike, parentWriter};
    EXPECT_EQ(entriesOf(dir.path()), expected);

    // Once the live writer is gone, its file is stale too.
    ::kill(alive, SIGKILL);
    ::waitpid(alive, nullptr, 0);
    EXPECT_EQ(removeStaleTemporaries(dir / "a.png"), 1);
    EXPECT_FALSE(std::filesystem::exists(dir / live));
    EXPECT_EQ(removeStaleTemporaries(dir / "a.png"), 0);
    EXPECT_TRUE(std::filesystem::exists(dir / otherTarget)); // b.png's own write will see to it
    writePng(dir / "b.png", image);
    EXPECT_FALSE(std::filesystem::exists(dir / otherTarget));
}

// A signal in the middle of a write: the handler unlinks the temporary, the process dies of
// the signal, the old file is untouched. The write is made long (an image of noise the encoder
// cannot squeeze) and the signal sent once the temporary exists. (tests/cli does the same to
// the shadelab binary, SIGKILL included.)
TEST(ImageIo, ASignalDuringTheWriteRemovesTheTemporaryAndKeepsTheOldFile) {
    test::TempDir dir;
    const int signals[] = {SIGTERM, SIGINT, SIGHUP};
    // The writers are forked first, before this process has written anything.
    pid_t children[3];
    int go[3][2];
    for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(::pipe(go[i]), 0);
        children[i] = ::fork();
        if (children[i] == 0) {
            // 128 MiB written and flushed to disk: the temporary exists for long enough that
            // the signal, sent once it appears, lands during the write (writePng encodes in
            // memory first, then writes the same way).
            const std::vector<std::uint8_t> big(std::size_t{128} << 20, 0x5a);
            char byte = 0;
            if (::read(go[i][0], &byte, 1) != 1) ::_exit(4);
            writeFileAtomically(dir / "keep.png", big);
            ::_exit(3); // finished before the signal came: the test fails on the status
        }
    }
    const Image before(2, 2, {9, 8, 7, 255});
    writePng(dir / "keep.png", before);
    for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(::write(go[i][1], "g", 1), 1);
        bool seen = false;
        for (int wait = 0; wait < 20000 && !seen; ++wait) {
            for (const std::string& name : entriesOf(dir.path()))
                if (temporaryFileWriter(name, "keep.png") == children[i]) seen = true;
            if (!seen) ::usleep(500);
        }
        EXPECT_TRUE(seen) << "writer " << i << " never started writing";
        ::kill(children[i], signals[i]);
        int status = 0;
        ::waitpid(children[i], &status, 0);
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signals[i])
            << "signal " << signals[i] << ": status " << status;
        EXPECT_EQ(entriesOf(dir.path()), std::set<std::string>{"keep.png"})
            << "signal " << signals[i];
        EXPECT_EQ(readImage(dir / "keep.png"), before);
    }
}

TEST(ImageIo, ErrorsNameTheFile) {
    test::TempDir dir;
    try {
        readImage(dir / "missing.png");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.png: no such file"), std::string::npos);
    }
    std::ofstream(dir / "broken.png") << "not a png";
    try {
        readImage(dir / "broken.png");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("broken.png"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace shadelab
