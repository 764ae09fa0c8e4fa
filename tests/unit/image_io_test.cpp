// PNG writing: round trip, and nothing half-written or lost when writing fails.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/image_io.h"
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
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++entries;
    EXPECT_EQ(entries, 2); // keep.png and folder.png, no .tmp left behind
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
