// libpng writes the bytes OpenImageIO's PNG writer wrote with the same settings, which is what
// shadelab wrote before issue 18. A binary of its own: it links OpenImageIO, which costs every
// process that links it 0.4 s of start-up, and the other unit tests need none of it.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/image_io.h"

namespace shadelab {
namespace {

// What encodePng wrote before it called libpng itself: OpenImageIO's PNG writer with zlib level
// 1 and no row filters (this test binary links OpenImageIO; shadelab opens it as a module).
std::vector<std::uint8_t> encodedByOpenImageIo(const Image& image) {
    std::vector<std::uint8_t> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    auto output = OIIO::ImageOutput::create("png");
    OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x08);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    EXPECT_TRUE(output && output->set_ioproxy(&memory) && output->open("memory.png", spec) &&
                output->write_image(OIIO::TypeDesc::UINT8, image.data()) && output->close());
    return bytes;
}

TEST(ImageIo, LibpngWritesTheBytesOpenImageIoWrote) {
    std::mt19937 random(7);
    const auto noise = [&](int width, int height) {
        Image image(width, height);
        for (std::size_t i = 0; i < image.byteCount(); ++i)
            image.data()[i] = static_cast<std::uint8_t>(random());
        return image;
    };
    Image gradient(800, 600); // a rendered frame's smooth shading over a flat background
    for (int y = 0; y < gradient.height(); ++y)
        for (int x = 0; x < gradient.width(); ++x)
            gradient.set(x, y,
                         x > 200 && x < 600 ? Rgba8{static_cast<std::uint8_t>(x / 4),
                                                    static_cast<std::uint8_t>(y / 3), 40, 255}
                                            : Rgba8{25, 25, 30, 255});
    for (const Image& image : {Image(1, 1, {1, 2, 3, 4}), noise(3, 2), noise(257, 129), gradient}) {
        const std::vector<std::uint8_t> ours = encodePng(image, "test");
        EXPECT_EQ(ours, encodedByOpenImageIo(image)) << image.width() << "x" << image.height();
        EXPECT_EQ(decodeImage(ours, "test"), image);
    }
    // The negative control: one pixel changed changes the bytes.
    Image changed = gradient;
    changed.set(400, 300, {0, 0, 0, 0});
    EXPECT_NE(encodePng(changed, "test"), encodedByOpenImageIo(gradient));
}

} // namespace
} // namespace shadelab
