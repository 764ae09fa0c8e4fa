// libshadelab-oiio.so: core/image_library.h's interface over OpenImageIO. It links OpenImageIO
// and nothing of shadelab's, so it can be opened by whichever program needs it.
#include <cstring>
#include <memory>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "core/image_library.h"

namespace shadelab {
namespace {

// An ImageInput and, for encoded bytes, the reader it reads them through.
class OiioReader final : public ImageReader {
public:
    OiioReader(std::unique_ptr<OIIO::ImageInput> input,
               std::unique_ptr<OIIO::Filesystem::IOMemReader> memory)
        : memory_(std::move(memory)), input_(std::move(input)) {}
    ~OiioReader() override { input_->close(); }

    int width() const override { return input_->spec().width; }
    int height() const override { return input_->spec().height; }
    int channels() const override { return input_->spec().nchannels; }

    bool read(int channels, std::uint8_t* out, std::string& error) override {
        if (input_->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, out)) return true;
        error = input_->geterror();
        return false;
    }

private:
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory_; // outlives input_, which reads it
    std::unique_ptr<OIIO::ImageInput> input_;
};

OIIO::ImageBuf wrap(const std::uint8_t* rgba, int width, int height) {
    const OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
    // ImageBuf wraps the pixels without copying; the algorithms used here only read them.
    return OIIO::ImageBuf(spec, const_cast<std::uint8_t*>(rgba));
}

class OiioLibrary final : public ImageLibrary {
public:
    std::string version() const override {
        const int v = OIIO::openimageio_version(); // 20407: major * 10000 + minor * 100 + patch
        return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." +
               std::to_string(v % 100);
    }

    std::unique_ptr<ImageReader> openFile(const std::string& path, std::string& error) override {
        // Keep alpha unassociated, as PNG stores it (OpenImageIO would premultiply by default).
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        auto input = OIIO::ImageInput::open(path, &config);
        if (!input) {
            error = OIIO::geterror();
            return nullptr;
        }
        return std::make_unique<OiioReader>(std::move(input), nullptr);
    }

    std::unique_ptr<ImageReader> openEncoded(std::span<const std::uint8_t> bytes,
                                             const char* format, std::string& error) override {
        auto input = OIIO::ImageInput::create(format);
        if (!input) {
            error = std::string("no ") + format + " decoder: " + OIIO::geterror();
            return nullptr;
        }
        auto memory = std::make_unique<OIIO::Filesystem::IOMemReader>(
            const_cast<std::uint8_t*>(bytes.data()), bytes.size());
        OIIO::ImageSpec config, spec;
        config.attribute("oiio:UnassociatedAlpha", 1); // glTF textures are not premultiplied
        const std::string name = std::string("memory.") + format; // the extension picks the decoder
        if (!input->set_ioproxy(memory.get()) || !input->open(name, spec, config)) {
            error = input->geterror();
            return nullptr;
        }
        return std::make_unique<OiioReader>(std::move(input), std::move(memory));
    }

    bool compare(const std::uint8_t* a, const std::uint8_t* b, int width, int height,
                 float failThreshold, float warnThreshold, ImageDifference& result,
                 std::string& error) override {
        const OIIO::ImageBuf bufferA = wrap(a, width, height), bufferB = wrap(b, width, height);
        const auto stats =
            OIIO::ImageBufAlgo::compare(bufferA, bufferB, failThreshold, warnThreshold);
        // `stats.error` is not an error here: OpenImageIO sets it whenever pixels fail.
        if (bufferA.has_error() || bufferB.has_error()) {
            error = bufferA.geterror() + bufferB.geterror();
            return false;
        }
        result = {stats.meanerror, stats.rms_error, stats.PSNR,  stats.maxerror,
                  stats.maxx,      stats.maxy,      stats.nfail, stats.nwarn};
        return true;
    }
};

} // namespace

extern "C" ImageLibrary* SHADELAB_IMAGE_LIBRARY_ENTRY() {
    static OiioLibrary library;
    return &library;
}

} // namespace shadelab
