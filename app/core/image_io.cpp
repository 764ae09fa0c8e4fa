#include "core/image_io.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <png.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/files.h"
#include "core/image_library.h"

namespace shadelab {
namespace fs = std::filesystem;
namespace {

// libpng's default error handler (which OpenImageIO 2.4's PNG reader keeps) prints
// "libpng error: ..." to stderr before OpenImageIO reports the same text to shadelab, which says
// it in its own one line. So stderr goes to /dev/null while an image is opened and decoded.
// (Process-wide: another thread's stderr output in that window is lost too; shadelab decodes
// before it starts the GL threads.)
class QuietStderr {
public:
    QuietStderr() {
        std::fflush(stderr);
        saved_ = ::dup(2);
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
        if (null >= 0) ::close(null);
    }
    ~QuietStderr() {
        std::fflush(stderr);
        if (saved_ >= 0) {
            ::dup2(saved_, 2);
            ::close(saved_);
        }
    }
    QuietStderr(const QuietStderr&) = delete;
    QuietStderr& operator=(const QuietStderr&) = delete;

private:
    int saved_ = -1;
};

// OpenImageIO's messages can span lines; an Error is one line.
std::string oneLine(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    while (!text.empty() && text.back() == ' ')
        text.pop_back();
    return text.empty() ? "unknown error" : text;
}

Image readOpened(ImageReader& input, const std::string& what) {
    const int width = input.width(), height = input.height();
    if (width <= 0 || height <= 0 || input.channels() <= 0)
        throw Error("{}: image has no pixels", what);
    if (static_cast<long long>(width) * height > kMaxImagePixels)
        throw Error("{}: image of {}x{} pixels is larger than shadelab's limit of {} pixels", what,
                    width, height, kMaxImagePixels);
    // Decoded straight into the RGBA8 image, with as many channels as the file has (at most 4),
    // then spread out in place from the last pixel back: no second copy of the pixels.
    const int channels = std::min(input.channels(), 4);
    Image image(width, height);
    std::uint8_t* out = image.data();
    std::string error;
    if (!input.read(channels, out, error))
        throw Error("{}: cannot decode image: {}", what, oneLine(error));
    if (channels == 4) return image;
    for (std::size_t i = static_cast<std::size_t>(width) * height; i-- > 0;) {
        const std::uint8_t* in = out + i * static_cast<std::size_t>(channels);
        const bool grey = channels < 3;
        const std::uint8_t r = in[0], g = grey ? in[0] : in[1], b = grey ? in[0] : in[2];
        const std::uint8_t a = channels == 2 ? in[1] : 255;
        out[i * 4 + 0] = r; // pixel i's source lies at or before its destination: read first
        out[i * 4 + 1] = g;
        out[i * 4 + 2] = b;
        out[i * 4 + 3] = a;
    }
    return image;
}

} // namespace

Image readImage(const fs::path& path) {
    requireRegularFile(path, path.string()); // a FIFO would block OpenImageIO's open
    ImageLibrary& library = imageLibrary();
    const QuietStderr quiet;
    std::string error;
    auto input = library.openFile(path.string(), error);
    if (!input) throw Error("{}: cannot read image: {}", path.string(), oneLine(error));
    return readOpened(*input, path.string());
}

namespace {

// A reader of `bytes`, its decoder picked by the signature, not by a file name (data URIs and
// .glb buffers have none).
std::unique_ptr<ImageReader> openEncoded(std::span<const std::uint8_t> bytes,
                                         const std::string& what) {
    const char* format = nullptr;
    if (bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' &&
        bytes[3] == 'G')
        format = "png";
    else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
        format = "jpeg";
    if (!format) throw Error("{}: not a PNG or JPEG image", what);
    ImageLibrary& library = imageLibrary();
    const QuietStderr quiet;
    std::string error;
    auto input = library.openEncoded(bytes, format, error);
    if (!input) throw Error("{}: cannot decode {}: {}", what, format, oneLine(error));
    return input;
}

} // namespace

ImageHeader readImageHeader(std::span<const std::uint8_t> bytes, const std::string& what) {
    const auto input = openEncoded(bytes, what);
    return {input->width(), input->height(), input->channels()};
}

Image decodeImage(std::span<const std::uint8_t> bytes, const std::string& what) {
    const auto input = openEncoded(bytes, what);
    const QuietStderr quiet;
    return readOpened(*input, what);
}

namespace {

// libpng reports an error by calling this, which must not return: it jumps back to
// encodeRows' setjmp (an exception cannot pass through libpng's C frames).
[[noreturn]] void pngFailed(png_structp png, png_const_charp message) {
    auto* problem = static_cast<std::string*>(png_get_error_ptr(png));
    *problem = message ? message : "unknown libpng error";
    png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {} // libpng's warnings are not the user's concern

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
    auto* bytes = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    bytes->insert(bytes->end(), data, data + length);
}
void flushNothing(png_structp) {}

// Everything between setjmp and libpng's calls is plain data, so a longjmp skips no
// destructor. False with `problem` set when libpng failed.
bool encodeRows(png_structp png, png_infop info, const Image& image, png_bytepp rows,
                std::vector<std::uint8_t>* bytes) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_write_fn(png, bytes, appendBytes, flushNothing);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()),
                 static_cast<png_uint_32>(image.height()), 8, PNG_COLOR_TYPE_RGB_ALPHA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    // The zero offset OpenImageIO's writer recorded: kept, so a frame is byte for byte the PNG
    // shadelab wrote before it encoded through libpng itself.
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    png_set_rows(png, info, rows);
    png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    return true;
}

} // namespace

std::vector<std::uint8_t> encodePng(const Image& image, const std::string& what) {
    if (image.empty()) throw Error("{}: refusing to write an empty image", what);
    std::string problem;
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &problem, pngFailed, pngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        throw Error("{}: cannot encode PNG: out of memory", what);
    }
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.height()));
    for (std::size_t y = 0; y < rows.size(); ++y)
        rows[y] =
            const_cast<png_bytep>(image.data() + y * static_cast<std::size_t>(image.width()) * 4);
    std::vector<std::uint8_t> bytes;
    // Compressed rendered frames are a fraction of the raw size; reserving it avoids regrowing.
    bytes.reserve(image.byteCount() / 4 + 1024);
    const bool encoded = encodeRows(png, info, image, rows.data(), &bytes);
    png_destroy_write_struct(&png, &info);
    if (!encoded) throw Error("{}: cannot encode PNG: {}", what, problem);
    return bytes;
}

void writePng(const fs::path& path, const Image& image) {
    writeFileAtomically(path, encodePng(image, path.string()));
}

std::string imageLibraryVersion() { return imageLibrary().version(); }

std::string pngLibraryVersion() { return png_get_libpng_ver(nullptr); }

} // namespace shadelab
