#pragma once
// Image files through OpenImageIO. Every function throws shadelab::Error with one line that
// names the file and the problem.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/image.h"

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
void writePng(const std::filesystem::path& path, const Image& image);

} // namespace shadelab
