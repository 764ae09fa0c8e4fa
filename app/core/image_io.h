#pragma once
// Image files through OpenImageIO. Every function throws shadelab::Error with one line that
// names the file and the problem.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <OpenImageIO/oiioversion.h>

#include "core/image.h"

// Declared only: the full ImageBuf header is heavy, and only OpenImageIO users need it.
OIIO_NAMESPACE_BEGIN
class ImageBuf;
OIIO_NAMESPACE_END

namespace shadelab {

// Reads any format OpenImageIO knows into RGBA8 (grey is spread to RGB, a missing alpha is 1).
Image readImage(const std::filesystem::path& path);

// Decodes an encoded image held in memory (a glTF texture: PNG or JPEG bytes). `what` names
// it in errors, e.g. "model.gltf: image 2".
Image decodeImage(std::span<const std::uint8_t> bytes, const std::string& what);

// Writes a PNG so that nothing half-written is ever seen: the pixels go to a temporary file in
// the same folder, which is renamed over `path` only once complete. Missing parent folders
// are created. Compression level 1 without row filters: for rendered frames it is several
// times faster than the library default for a slightly larger file (see docs/DESIGN.md).
// Interrupted: SIGINT, SIGTERM or SIGHUP (where the program left them at their default action)
// unlink the temporary in flight, then the process dies of the signal as before. SIGKILL
// cannot be caught: its temporary stays until the next writePng of the same target, which
// first calls removeStaleTemporaries().
void writePng(const std::filesystem::path& path, const Image& image);

// Any file written the same way (the bench's CSV, JSON and report; the assets): a temporary in
// the same folder renamed over `path`, with the same signal and stale cleanup. Throws Error.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// writePng's temporary for `target` (a file name): ".TARGET.PID.N.tmp", N counting the
// process's writes.
std::string temporaryPngName(const std::string& target, long pid, unsigned counter);

// The writer's PID if `name` is a temporary of `target` in that pattern, else nothing.
std::optional<long> temporaryPngWriter(const std::string& name, const std::string& target);

// Removes the temporaries of `path` (in its folder, matching the pattern exactly) whose writer
// process no longer exists; returns how many. A live writer's file, another target's and any
// other name are left alone. (A PID reused since is taken as alive: the file stays.)
int removeStaleTemporaries(const std::filesystem::path& path);

// The same pixels as an RGBA8 ImageBuf, without a copy, for ImageBufAlgo: the buffer writes
// into `image` and must not outlive it.
OIIO::ImageBuf imageBufView(Image& image);

} // namespace shadelab
