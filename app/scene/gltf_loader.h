#pragma once
// glTF 2.0 (.gltf and .glb) -> Scene, through tinygltf, with shadelab's own checks on top:
// accessor and buffer-view bounds, index ranges, finite positions, cycles in the node graph.
// Images are decoded by OpenImageIO (core/image_io). Anything wrong with the file throws
// shadelab::Error naming the file and the problem; anything skipped is reported as a warning.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace shadelab {

// The memory budgets of one model file (docs/hostile.md, "Memory"), as a function of the bytes
// it made shadelab read (the file and every buffer and image file it names): the values its
// accessors may decode, summed over every read (a primitive that reuses an accessor counts it
// again), and the pixels of the images its drawn materials use. A file that asks for more is
// refused, before the allocation, in one line naming the budget.
inline std::uint64_t decodedValueBudget(std::uint64_t inputBytes) {
    return (std::uint64_t{1} << 22) + 2 * inputBytes;
}
inline std::uint64_t decodedPixelBudget(std::uint64_t inputBytes) {
    return (std::uint64_t{1} << 24) + 16 * inputBytes;
}

struct GltfLoadOptions {
    int scene = -1; // -1: the file's default scene (or its first, or every root node)
};

struct LoadedScene {
    Scene scene;
    std::vector<std::string> warnings; // each names the file and what was skipped
};

LoadedScene loadGltf(const std::filesystem::path& path, const GltfLoadOptions& options = {});

// The same from bytes in memory (the fuzzer's entry point): `file` names it in messages,
// `folder` is where its relative URIs point (reads stay inside it).
LoadedScene loadGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& file,
                               const std::filesystem::path& folder,
                               const GltfLoadOptions& options = {});

} // namespace shadelab
