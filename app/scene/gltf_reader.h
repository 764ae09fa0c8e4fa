#pragma once
// The loader's first job, as Filament's gltfio splits it: reading and checking a glTF file
// before anything is built from it (scene/gltf_scene_builder.cpp builds the Scene). In order: the
// GLB container, the JSON's nesting depth, the document against the specification
// (scene/gltf_schema.h), data URIs decoded once, then tinygltf parses, with every file it reads
// going through shadelab's sandbox (the model's folder, regular files only, the read budget).
// Images are not decoded here: their encoded bytes are kept for the scene builder, which decodes
// the drawn ones. docs/hostile.md lists what is checked and what each defect gets.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace shadelab {

// The most bytes one model may make shadelab read: the file and every file it names, together.
constexpr std::uintmax_t kMaxReadBytes = std::uintmax_t{1} << 30;

struct GltfDocument {
    tinygltf::Model model;                                // checked, buffers loaded
    std::vector<std::vector<std::uint8_t>> encodedImages; // by image index: bytes of URI images
    std::uint64_t bytesRead = 0;                          // the file and every file it named
    std::vector<std::string> warnings;                    // each names the file
};

// Throws shadelab::Error naming the file (and the JSON pointer) for anything broken.
GltfDocument readGltfDocument(std::span<const std::uint8_t> bytes, const std::string& file,
                              const std::filesystem::path& folder);
// The same from the file's bytes, which it may rewrite in place (large data URIs are decoded
// from them before the JSON is parsed): no copy of the file is made.
GltfDocument readGltfDocument(std::vector<std::uint8_t> bytes, const std::string& file,
                              const std::filesystem::path& folder);

} // namespace shadelab
