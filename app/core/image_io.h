#pragma once
// Image files through OpenImageIO. Every function throws shadelab::Error with one line that
// names the file and the problem.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <OpenImageIO/oiioversion.h>

#include "core/image.h"

// Declared only: the full ImageBuf header is heavy, and only OpenImageIO users need it.
OIIO_NAMESPACE_BEGIN
class ImageBuf;
OIIO_NAMESPACE_END

namespace shadelab {

// Reads any format OpenImageIO knows into RGBA8 (grey is spread to RGB, a missing alpha is 1),
// at most kMaxImagePixels (core/image.h). Decoded in place: the RGBA8 image is the only copy of the pixels.
Image readImage(const std::filesystem::path& path);

struct ImageHeader {
    int width = 0, height = 0, channels = 0;
};

// The size of an encoded PNG or JPEG, from its header alone (nothing decoded).
ImageHeader readImageHeader(std::span<const std::uint8_t> bytes, const std::string& what);

// Decodes an encoded image held in memory (a glTF texture: PNG or JPEG bytes). `what` names
// it in errors, e.g. "model.gltf: image 2".
Image decodeImage(std::span<const std::uint8_t> bytes, const std::string& what);

// A PNG in memory: RGBA8, unassociated alpha, zlib level 1 without row filters (for rendered
// frames several times faster than the library's default for a slightly larger file; see
// docs/DESIGN.md). `what` names the image in errors.
std::vector<std::uint8_t> encodePng(const Image& image, const std::string& what);

// encodePng, then writeFileAtomically (core/atomic_write.h): the old file stays as it was
// unless the new one is complete on disk. For several files that land together, stage each
// encodePng into a FileSet.
void writePng(const std::filesystem::path& path, const Image& image);

// The version of OpenImageIO as it runs ("2.4.7").
std::string imageLibraryVersion();

// The same pixels as an RGBA8 ImageBuf, without a copy, for ImageBufAlgo: the buffer writes
// into `image` and must not outlive it.
OIIO::ImageBuf imageBufView(Image& image);

} // namespace shadelab
