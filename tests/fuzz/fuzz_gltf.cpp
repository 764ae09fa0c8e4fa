// libFuzzer target over glTF loading and shadelab's validation: any bytes, as .gltf or .glb,
// must load or be refused with shadelab::Error; a crash, a hang, a sanitizer report or an
// escaping file read is a bug. Built with clang (tests/fuzz/run_fuzz.sh).
#include <cstdint>
#include <filesystem>

#include "core/error.h"
#include "scene/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // Relative URIs point into an empty folder, so external files resolve to nothing.
    static const std::filesystem::path folder = [] {
        const auto path = std::filesystem::temp_directory_path() / "shadelab-fuzz-empty";
        std::filesystem::create_directories(path);
        return path;
    }();
    try {
        shadelab::loadGltfFromMemory({data, size}, "fuzz-input", folder);
    } catch (const shadelab::Error&) {
    }
    return 0;
}
