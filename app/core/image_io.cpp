#include "core/image_io.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/files.h"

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
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text.empty() ? "unknown error" : text;
}

Image readOpened(OIIO::ImageInput& input, const std::string& what) {
    const OIIO::ImageSpec& spec = input.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error("{}: image has no pixels", what);
    if (static_cast<long long>(spec.width) * spec.height > kMaxImagePixels)
        throw Error("{}: image of {}x{} pixels is larger than shadelab's limit of {} pixels", what,
                    spec.width, spec.height, kMaxImagePixels);
    // Decoded straight into the RGBA8 image, with as many channels as the file has (at most 4),
    // then spread out in place from the last pixel back: no second copy of the pixels.
    const int channels = std::min(spec.nchannels, 4);
    Image image(spec.width, spec.height);
    std::uint8_t* out = image.data();
    if (!input.read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, out))
        throw Error("{}: cannot decode image: {}", what, oneLine(input.geterror()));
    if (channels == 4) return image;
    for (std::size_t i = static_cast<std::size_t>(spec.width) * spec.height; i-- > 0;) {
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
    // Keep alpha unassociated, as PNG stores it (OpenImageIO would premultiply by default).
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    const QuietStderr quiet;
    auto input = OIIO::ImageInput::open(path.string(), &config);
    if (!input)
        throw Error("{}: cannot read image: {}", path.string(), oneLine(OIIO::geterror()));
    return readOpened(*input, path.string());
}

namespace {

// An ImageInput reading `bytes` through `reader`, picked by the signature, not by a file name
// (data URIs and .glb buffers have none).
std::unique_ptr<OIIO::ImageInput> openEncoded(std::span<const std::uint8_t> bytes, const std::string& what,
                                              OIIO::Filesystem::IOMemReader& reader) {
    const char* format = nullptr;
    if (bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
        format = "png";
    else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
        format = "jpeg";
    if (!format) throw Error("{}: not a PNG or JPEG image", what);
    const std::string name = std::string("memory.") + format; // the extension picks the decoder
    auto input = OIIO::ImageInput::create(format);
    if (!input) throw Error("{}: no {} decoder: {}", what, format, oneLine(OIIO::geterror()));
    OIIO::ImageSpec config, spec;
    config.attribute("oiio:UnassociatedAlpha", 1); // glTF textures are not premultiplied
    if (!input->set_ioproxy(&reader) || !input->open(name, spec, config))
        throw Error("{}: cannot decode {}: {}", what, format, oneLine(input->geterror()));
    return input;
}

} // namespace

ImageHeader readImageHeader(std::span<const std::uint8_t> bytes, const std::string& what) {
    const QuietStderr quiet;
    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    auto input = openEncoded(bytes, what, reader);
    const OIIO::ImageSpec& spec = input->spec();
    ImageHeader header{spec.width, spec.height, spec.nchannels};
    input->close();
    return header;
}

Image decodeImage(std::span<const std::uint8_t> bytes, const std::string& what) {
    const QuietStderr quiet;
    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    auto input = openEncoded(bytes, what, reader);
    Image image = readOpened(*input, what);
    input->close();
    return image;
}

std::vector<std::uint8_t> encodePng(const Image& image, const std::string& what) {
    if (image.empty()) throw Error("{}: refusing to write an empty image", what);
    auto output = OIIO::ImageOutput::create("png");
    if (!output) throw Error("{}: no PNG encoder: {}", what, oneLine(OIIO::geterror()));
    std::vector<std::uint8_t> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x08); // libpng's PNG_FILTER_NONE
    spec.attribute("oiio:UnassociatedAlpha", 1); // GL's alpha is not premultiplied: store as is
    if (!output->set_ioproxy(&memory) || !output->open("memory.png", spec) ||
        !output->write_image(OIIO::TypeDesc::UINT8, image.data()) || !output->close())
        throw Error("{}: cannot encode PNG: {}", what, oneLine(output->geterror()));
    return bytes;
}

void writePng(const fs::path& path, const Image& image) {
    writeFileAtomically(path, encodePng(image, path.string()));
}

OIIO::ImageBuf imageBufView(Image& image) {
    const OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    return OIIO::ImageBuf(spec, image.data());
}

std::string imageLibraryVersion() {
    const int v = OIIO::openimageio_version(); // 20407: major * 10000 + minor * 100 + patch
    return fmt::format("{}.{}.{}", v / 10000, v / 100 % 100, v % 100);
}

} // namespace shadelab
