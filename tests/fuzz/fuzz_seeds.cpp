// Writes the fuzzer's seeds for the hostile classes of docs/hostile.md into a folder (the
// corpus run_fuzz.sh builds): deep nesting, GLB chunk lengths, image buffer views. Each seed
// is the unit tests' own input (tests/support/hostile_gltf.h), so the fuzzer starts at the
// edge of each check.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "support/hostile_gltf.h"

namespace {

void write(const std::filesystem::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
        std::fprintf(stderr, "fuzz_seeds: cannot write %s\n", path.c_str());
        std::exit(1);
    }
}

void write(const std::filesystem::path& path, const std::string& text) {
    write(path, text.data(), text.size());
}

void write(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    write(path, bytes.data(), bytes.size());
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: shadelab_fuzz_seeds FOLDER\n");
        return 2;
    }
    using namespace shadelab::test;
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    write(folder / "hostile-nesting-64.gltf", deeplyNestedExtras(64));
    write(folder / "hostile-nesting-4000.gltf", deeplyNestedExtras(4000));
    write(folder / "hostile-glb-bin-past-end.glb", glbBinChunkPastTheFile(8));
    write(folder / "hostile-glb-bin-past-end-4.glb", glbBinChunkPastTheFile(4));
    write(folder / "hostile-image-view-valid.glb", glbImageView(0, tinyPng().size()));
    write(folder / "hostile-image-view-past-buffer.glb", glbImageView(0, tinyPng().size() + 4096));
    write(folder / "hostile-image-view-far-offset.glb", glbImageView(std::uint64_t{1} << 40, tinyPng().size()));
    TestGltf textured = texturedTriangle();
    textured.addView(tinyPng());
    textured.json["images"] = {{{"uri", "data:image/png;base64," + TestGltf::base64(tinyPng())}}};
    write(folder / "hostile-image-data-uri.gltf", textured.embeddedText());
    return 0;
}
