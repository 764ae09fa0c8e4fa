#pragma once
// Image files. Reading goes through OpenImageIO (core/image_library.h, loaded on first use);
// writing PNG, which every render does, through libpng alone. Every function throws
// shadelab::Error with one line that names the file and the problem.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace shadelab {

// Reads any format OpenImageIO knows into RGBA8 (grey is spread to RGB, a missing alpha is 1),
// at most kMaxImagePixels (core/image.h). Decoded in place: the RGBA8 image is the only copy of the
// pixels.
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
// docs/DESIGN.md), through libpng: the same bytes OpenImageIO's PNG writer made with these
// settings, which shadelab used before (tests/unit/image_io_test.cpp holds them equal). `what`
// names the image in errors.
std::vector<std::uint8_t> encodePng(const Image& image, const std::string& what);

// encodePng, then writeFileAtomically (core/atomic_write.h): the old file stays as it was
// unless the new one is complete on disk. For several files that land together, stage each
// encodePng into a FileSet.
void writePng(const std::filesystem::path& path, const Image& image);

// The version of OpenImageIO as it runs ("2.4.7"; loads the image module).
std::string imageLibraryVersion();

// The version of libpng as it runs ("1.6.39").
std::string pngLibraryVersion();

} // namespace shadelab
