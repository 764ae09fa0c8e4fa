// shadelab_hostile_files FOLDER [--seeds]: writes the hostile inputs of docs/hostile.md into
// FOLDER, each the unit tests' own (tests/support/hostile_gltf.h). The memory test renders
// them all; with --seeds only the small ones are written, as the fuzzer's seeds
// (tests/fuzz/run_fuzz.sh), so that it starts at the edge of each check.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "support/hostile_gltf.h"

namespace {

void write(const std::filesystem::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
        std::fprintf(stderr, "shadelab_hostile_files: cannot write %s\n", path.c_str());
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
    const bool seeds = argc == 3 && std::strcmp(argv[2], "--seeds") == 0;
    if (argc != 2 && !seeds) {
        std::fprintf(stderr, "usage: shadelab_hostile_files FOLDER [--seeds]\n");
        return 2;
    }
    using namespace shadelab::test;
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    // Crashes and hangs (issue 11): deep nesting, GLB chunk lengths, image buffer views.
    write(folder / "nesting-64.gltf", deeplyNestedExtras(64));
    write(folder / "nesting-4000.gltf", deeplyNestedExtras(4000));
    write(folder / "glb-bin-past-end.glb", glbBinChunkPastTheFile(8));
    write(folder / "glb-bin-past-end-4.glb", glbBinChunkPastTheFile(4));
    write(folder / "image-view-valid.glb", glbImageView(0, tinyPng().size()));
    write(folder / "image-view-past-buffer.glb", glbImageView(0, tinyPng().size() + 4096));
    write(folder / "image-view-far-offset.glb",
          glbImageView(std::uint64_t{1} << 40, tinyPng().size()));
    write(folder / "image-data-uri.gltf", texturedWithImages({tinyPng()}, 0));
    // Memory (issue 13): a few kilobytes that ask for gigabytes.
    write(folder / "accessor-past-view.gltf", accessorPastItsView((std::size_t{1} << 26) - 1));
    write(folder / "stride-past-view.gltf", strideBeyondItsView((std::size_t{1} << 26) - 1));
    write(folder / "zero-accessors.gltf", zeroAccessors(64, std::size_t{1} << 20));
    write(folder / "image-header-huge.gltf", texturedWithImages({zeroPng(16384, 16384, true)}, 0));
    if (seeds) return 0;
    const std::vector<std::uint8_t> huge = zeroPng(16384, 16384); // 1 GiB of pixels in about 1 MB
    write(folder / "huge.png", huge);
    write(folder / "unused-huge-images.gltf", texturedWithImages({huge, huge, huge, huge}, -1));
    write(folder / "used-large-image.gltf", texturedWithImages({zeroPng(8192, 8192)}, 0));
    write(folder / "big-data-uri.gltf", bigDataUri(64));
    return 0;
}
