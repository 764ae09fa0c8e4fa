#include "core/image_io.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <string_view>
#include <system_error>

#include <signal.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "core/files.h"

namespace shadelab {
namespace fs = std::filesystem;
namespace {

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
    constexpr long long maxPixels = 1LL << 28; // 256 Mpixel, 1 GiB as RGBA8
    if (static_cast<long long>(spec.width) * spec.height > maxPixels)
        throw Error("{}: image of {}x{} pixels is larger than shadelab accepts", what, spec.width,
                    spec.height);
    const int channels = spec.nchannels;
    std::vector<std::uint8_t> raw(static_cast<std::size_t>(spec.width) * spec.height * channels);
    if (!input.read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, raw.data()))
        throw Error("{}: cannot decode image: {}", what, oneLine(input.geterror()));

    Image image(spec.width, spec.height);
    std::uint8_t* out = image.data();
    for (std::size_t i = 0, n = static_cast<std::size_t>(spec.width) * spec.height; i < n; ++i) {
        const std::uint8_t* in = &raw[i * channels];
        const bool grey = channels < 3;
        out[i * 4 + 0] = in[0];
        out[i * 4 + 1] = grey ? in[0] : in[1];
        out[i * 4 + 2] = grey ? in[0] : in[2];
        out[i * 4 + 3] = channels == 2 ? in[1] : channels >= 4 ? in[3] : 255;
    }
    return image;
}

// --- temporaries a signal would leave behind ------------------------------------------------
// A writePng in flight registers its temporary's path here, preformatted, so that a handler for
// SIGINT, SIGTERM or SIGHUP can unlink it with nothing but async-signal-safe calls (an atomic
// load, unlink) before the process dies of the signal as it would have without the handler.
struct InFlight {
    std::atomic<int> state{0}; // 0 free, 1 being filled, 2 armed (path holds a temporary)
    char path[4096];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads these");
constexpr int kSlots = 16; // concurrent writes beyond this just go without the signal cleanup
InFlight gInFlight[kSlots];
constexpr int kCleanedSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTemporariesAndDie(int signalNumber) {
    for (InFlight& slot : gInFlight)
        if (slot.state.load() == 2) ::unlink(slot.path);
    // Die of the same signal, with its default action (it is blocked while the handler runs,
    // so it arrives on return).
    std::signal(signalNumber, SIG_DFL);
    std::raise(signalNumber);
}

// Installed once, only where the signal still has its default action: a program's own handler
// is left alone, and so is an ignored signal (nohup, a background job's SIGINT).
void installSignalCleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int signalNumber : kCleanedSignals) {
            struct sigaction current {};
            if (::sigaction(signalNumber, nullptr, &current) != 0 || current.sa_handler != SIG_DFL ||
                (current.sa_flags & SA_SIGINFO))
                continue;
            struct sigaction cleanup {};
            cleanup.sa_handler = removeTemporariesAndDie;
            sigemptyset(&cleanup.sa_mask);
            for (int other : kCleanedSignals) sigaddset(&cleanup.sa_mask, other);
            cleanup.sa_flags = SA_RESTART;
            ::sigaction(signalNumber, &cleanup, nullptr);
        }
    });
}

// Registers `temporary` for the signal handler; -1 when every slot is taken or the path is too
// long (the write then goes on without the signal cleanup).
int armTemporary(const std::string& temporary) {
    if (temporary.size() >= sizeof(InFlight::path)) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (!gInFlight[i].state.compare_exchange_strong(expected, 1)) continue;
        std::memcpy(gInFlight[i].path, temporary.c_str(), temporary.size() + 1);
        gInFlight[i].state.store(2); // the path is complete before the handler may read it
        return i;
    }
    return -1;
}

void disarmTemporary(int slot) {
    if (slot >= 0) gInFlight[slot].state.store(0);
}

bool allDigits(std::string_view text) {
    return !text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos;
}

} // namespace

std::string temporaryPngName(const std::string& target, long pid, unsigned counter) {
    return fmt::format(".{}.{}.{}.tmp", target, pid, counter);
}

std::optional<long> temporaryPngWriter(const std::string& name, const std::string& target) {
    // .TARGET.PID.N.tmp, read from the end: TARGET may hold dots itself.
    std::string_view rest = name;
    if (!rest.starts_with('.') || !rest.ends_with(".tmp")) return std::nullopt;
    rest.remove_prefix(1);
    rest.remove_suffix(4);
    const auto counterDot = rest.rfind('.');
    if (counterDot == std::string_view::npos || !allDigits(rest.substr(counterDot + 1))) return std::nullopt;
    rest = rest.substr(0, counterDot);
    const auto pidDot = rest.rfind('.');
    if (pidDot == std::string_view::npos || rest.substr(0, pidDot) != target) return std::nullopt;
    const std::string_view pid = rest.substr(pidDot + 1);
    if (!allDigits(pid) || pid.size() > 9) return std::nullopt; // Linux PIDs are below 2^22
    return std::stol(std::string(pid));
}

int removeStaleTemporaries(const fs::path& path) {
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string target = path.filename().string();
    int removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
        const std::optional<long> writer = temporaryPngWriter(it->path().filename().string(), target);
        if (!writer || *writer == ::getpid() || *writer <= 0) continue;
        // Only a writer that no longer exists: EPERM means alive under another user.
        if (::kill(static_cast<pid_t>(*writer), 0) == 0 || errno != ESRCH) continue;
        std::error_code removeError;
        if (fs::remove(it->path(), removeError)) ++removed;
    }
    return removed;
}

Image readImage(const fs::path& path) {
    requireRegularFile(path, path.string()); // a FIFO would block OpenImageIO's open
    // Keep alpha unassociated, as PNG stores it (OpenImageIO would premultiply by default).
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto input = OIIO::ImageInput::open(path.string(), &config);
    if (!input)
        throw Error("{}: cannot read image: {}", path.string(), oneLine(OIIO::geterror()));
    return readOpened(*input, path.string());
}

Image decodeImage(std::span<const std::uint8_t> bytes, const std::string& what) {
    // Pick the decoder from the signature, not from a file name (data URIs and .glb buffers
    // have none).
    const char* format = nullptr;
    if (bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
        format = "png";
    else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
        format = "jpeg";
    if (!format) throw Error("{}: not a PNG or JPEG image", what);

    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    const std::string name = std::string("memory.") + format; // the extension picks the decoder
    auto input = OIIO::ImageInput::create(format);
    if (!input) throw Error("{}: no {} decoder: {}", what, format, oneLine(OIIO::geterror()));
    OIIO::ImageSpec config, spec;
    config.attribute("oiio:UnassociatedAlpha", 1); // glTF textures are not premultiplied
    if (!input->set_ioproxy(&reader) || !input->open(name, spec, config))
        throw Error("{}: cannot decode {}: {}", what, format, oneLine(input->geterror()));
    Image image = readOpened(*input, what);
    input->close();
    return image;
}

void writePng(const fs::path& path, const Image& image) {
    if (image.empty()) throw Error("{}: refusing to write an empty image", path.string());
    std::error_code ec;
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec) throw Error("{}: cannot create folder {}: {}", path.string(), parent.string(), ec.message());

    // What a writer killed by SIGKILL (or a power cut) left behind for this target.
    removeStaleTemporaries(path);
    installSignalCleanup();

    // Unique per process and call, in the target's folder so rename() cannot cross devices.
    static std::atomic<unsigned> counter{0};
    const fs::path temporary =
        parent / temporaryPngName(path.filename().string(), ::getpid(), counter++);
    auto output = OIIO::ImageOutput::create("png");
    if (!output) throw Error("{}: no PNG encoder: {}", path.string(), oneLine(OIIO::geterror()));
    const int slot = armTemporary(temporary.string()); // before the file exists
    struct Disarm {
        int slot;
        ~Disarm() { disarmTemporary(slot); } // after the rename or the removal
    } disarm{slot};
    OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x08); // libpng's PNG_FILTER_NONE
    spec.attribute("oiio:UnassociatedAlpha", 1); // GL's alpha is not premultiplied: store as is
    const auto fail = [&](const std::string& problem) {
        fs::remove(temporary, ec);
        throw Error("{}: cannot write PNG: {}", path.string(), oneLine(problem));
    };
    if (!output->open(temporary.string(), spec)) fail(output->geterror());
    if (!output->write_image(OIIO::TypeDesc::UINT8, image.data())) fail(output->geterror());
    if (!output->close()) fail(output->geterror());
    fs::rename(temporary, path, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw Error("{}: cannot write PNG: {}", path.string(), ec.message());
    }
}

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
    std::error_code ec;
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec) throw Error("{}: cannot create folder {}: {}", path.string(), parent.string(), ec.message());
    // The same temporaries, signal cleanup and stale cleanup as writePng.
    removeStaleTemporaries(path);
    installSignalCleanup();
    static std::atomic<unsigned> counter{0};
    const fs::path temporary =
        parent / temporaryPngName(path.filename().string(), ::getpid(), counter++);
    const int slot = armTemporary(temporary.string());
    struct Disarm {
        int slot;
        ~Disarm() { disarmTemporary(slot); }
    } disarm{slot};
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) {
            const std::string problem = std::strerror(errno);
            fs::remove(temporary, ec);
            throw Error("{}: cannot write: {}", path.string(), problem);
        }
    }
    fs::rename(temporary, path, ec);
    if (ec) {
        const std::string problem = ec.message();
        fs::remove(temporary, ec);
        throw Error("{}: cannot write: {}", path.string(), problem);
    }
}

OIIO::ImageBuf imageBufView(Image& image) {
    const OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
    return OIIO::ImageBuf(spec, image.data());
}

} // namespace shadelab
