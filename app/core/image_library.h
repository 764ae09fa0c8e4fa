#pragma once
// What only OpenImageIO does for shadelab (decoding images of any format, comparing), behind one
// interface that libshadelab-oiio.so implements. The module is opened on first use: a command that
// needs none of this (render of an untextured model, --help) never loads OpenImageIO and the 260
// libraries Debian's build of it brings. Plain types only cross the boundary; errors come back as
// text (no exception crosses it).
//
// Encoding PNG, which every render does, is core/png.h's, through libpng.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace shadelab {

// An image opened for decoding: its header is read, its pixels not yet.
class ImageReader {
public:
    virtual ~ImageReader() = default;
    virtual int width() const = 0;
    virtual int height() const = 0;
    virtual int channels() const = 0;
    // Decodes the first `channels` channels as 8-bit into `out` (width * height * channels
    // bytes, rows top to bottom). False with `error` set when the data is broken.
    virtual bool read(int channels, std::uint8_t* out, std::string& error) = 0;
};

// ImageBufAlgo::compare's statistics over two RGBA8 images, as fractions of full scale.
struct ImageDifference {
    double meanError = 0, rmsError = 0, psnr = 0, maxError = 0;
    int maxX = 0, maxY = 0;
    std::uint64_t failing = 0, warning = 0;
};

class ImageLibrary {
public:
    virtual ~ImageLibrary() = default;

    virtual std::string version() const = 0; // "2.4.7"

    // Opens a file of any format OpenImageIO reads, or encoded bytes of `format` ("png",
    // "jpeg") held in memory (`bytes` must outlive the reader). Alpha stays unassociated.
    // Null with `error` set when it cannot.
    virtual std::unique_ptr<ImageReader> openFile(const std::string& path, std::string& error) = 0;
    virtual std::unique_ptr<ImageReader> openEncoded(std::span<const std::uint8_t> bytes,
                                                     const char* format, std::string& error) = 0;

    // a and b: width * height RGBA8 pixels each. False with `error` set on failure.
    virtual bool compare(const std::uint8_t* a, const std::uint8_t* b, int width, int height,
                         float failThreshold, float warnThreshold, ImageDifference& result,
                         std::string& error) = 0;
};

// The module's one entry point. Its name carries the interface's version: a module built for
// another layout of ImageLibrary is refused by name, not called.
#define SHADELAB_IMAGE_LIBRARY_ENTRY shadelab_image_library_v2
#define SHADELAB_IMAGE_LIBRARY_NAME "shadelab_image_library_v2"
extern "C" ImageLibrary* SHADELAB_IMAGE_LIBRARY_ENTRY();

// The image library, the module loaded on first call (thread-safe). Throws Error naming the
// module and why it cannot be loaded.
ImageLibrary& imageLibrary();

} // namespace shadelab
