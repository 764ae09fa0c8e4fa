// Hostile model files (docs/hostile.md): what tinygltf would trust is checked before it
// dereferences, and files that are not files are refused before anything opens them. Under
// the sanitizer build (label sanitize) these same tests are where an out-of-bounds read would
// be reported.
#include <gtest/gtest.h>

#include <fstream>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/gltf_loader.h"
#include "support/hostile_gltf.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

using test::TempDir;
using test::TestGltf;

std::string errorOfBytes(const std::vector<std::uint8_t>& bytes, const std::filesystem::path& folder) {
    try {
        loadGltfFromMemory(bytes, "hostile.glb", folder);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

std::string errorOfFile(const std::filesystem::path& path) {
    try {
        loadGltf(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(HostileFiles, JsonNestedBeyondTheLimitIsRefusedBeforeTinygltfRecursesIntoIt) {
    TempDir dir;
    // 20,000 levels overflowed tinygltf's recursive conversion (a 40 KB file).
    const std::string message = errorOfBytes(bytesOf(test::deeplyNestedExtras(20000)), dir.path());
    EXPECT_HAS(message, "hostile.glb: not a valid glTF file: its JSON nests deeper than shadelab's limit of 256");
    // Below the limit the same file loads: the check is about depth, nothing else.
    EXPECT_EQ(errorOfBytes(bytesOf(test::deeplyNestedExtras(200)), dir.path()), "");
}

TEST(HostileFiles, TextThatIsNotJsonIsNamedSo) {
    TempDir dir;
    const std::string message = errorOfBytes(bytesOf("{\"asset\": {\"version\": \"2.0\"}, oops}"), dir.path());
    // Where (as an editor counts) and what, not nlohmann's "[json.exception.parse_error.101] ..."
    EXPECT_EQ(message, "hostile.glb: not a valid glTF file: it is not JSON: line 1, column 31: invalid literal");
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // A number past a double's range is nlohmann's out_of_range, not a parse_error: refused
    // the same way (the fuzz test found it terminating the process).
    EXPECT_EQ(errorOfBytes(bytesOf("{\"asset\": {\"version\": \"2.0\"}, \"x\": -3e2583}"), dir.path()),
              "hostile.glb: not a valid glTF file: it is not JSON: number overflow parsing '-3e2583'");
}

TEST(HostileFiles, GlbBinChunkPastTheEndOfTheFileIsRefused) {
    TempDir dir;
    // The BIN chunk declares 8 (or 4) bytes more than follow its header: tinygltf's check
    // forgot the chunk header and read them from beyond the file.
    for (int extra : {8, 4}) {
        const std::string message = errorOfBytes(test::glbBinChunkPastTheFile(extra), dir.path());
        EXPECT_HAS(message, "hostile.glb: not a valid glTF binary file: the chunk at byte");
        EXPECT_HAS(message, fmt::format("{} more than the file holds", extra));
    }
    // The honest file loads.
    TestGltf honest = test::texturedTriangle();
    honest.json.erase("materials");
    honest.json.erase("textures");
    honest.json["meshes"][0]["primitives"][0].erase("material");
    EXPECT_EQ(errorOfBytes(honest.binaryBytes(), dir.path()), "");
}

TEST(HostileFiles, GlbHeadersThatDisagreeWithTheFileAreRefused) {
    TempDir dir;
    std::vector<std::uint8_t> glb = test::glbImageView(0, test::tinyPng().size());
    EXPECT_EQ(errorOfBytes(glb, dir.path()), "");
    std::vector<std::uint8_t> truncated(glb.begin(), glb.end() - 4);
    EXPECT_HAS(errorOfBytes(truncated, dir.path()), "its header says");
    std::vector<std::uint8_t> version = glb;
    version[4] = 1;
    EXPECT_HAS(errorOfBytes(version, dir.path()), "GLB version 1; shadelab reads glTF 2.0");
    std::vector<std::uint8_t> jsonPastEnd = glb;
    jsonPastEnd[14] = 0x7f; // JSON chunk length + 8 MiB
    EXPECT_HAS(errorOfBytes(jsonPastEnd, dir.path()), "the JSON chunk of");
    std::vector<std::uint8_t> tiny(glb.begin(), glb.begin() + 12);
    EXPECT_HAS(errorOfBytes(tiny, dir.path()), "12 bytes is shorter than a GLB header");
}

TEST(HostileFiles, ImageBufferViewsAreCheckedBeforeTheirBytesAreRead) {
    TempDir dir;
    // A view 2^40 bytes into its buffer was a SIGSEGV in the PNG decoder; one that runs past
    // the buffer made it read past the heap block.
    // Both are refused with the view's JSON pointer, before tinygltf reads the image.
    EXPECT_EQ(errorOfBytes(test::glbImageView(std::uint64_t{1} << 40, test::tinyPng().size()), dir.path()),
              "hostile.glb: /bufferViews/2: bytes 1099511627836..1099511627911 run past the end of buffer 0 (135 bytes)");
    EXPECT_EQ(errorOfBytes(test::glbImageView(0, test::tinyPng().size() + 4096), dir.path()),
              "hostile.glb: /bufferViews/2: bytes 60..4231 run past the end of buffer 0 (135 bytes)");
    // In range, the same view decodes: orange over sky blue.
    const LoadedScene loaded = loadGltfFromMemory(test::glbImageView(0, test::tinyPng().size()), "ok.glb", dir.path());
    ASSERT_EQ(loaded.scene.images.size(), 1u);
    ASSERT_EQ(loaded.scene.images[0].height(), 2);
    EXPECT_EQ(loaded.scene.images[0].at(0, 0).r, 255);
    EXPECT_EQ(loaded.scene.images[0].at(0, 1).b, 255);
}

TEST(HostileFiles, UrisThatNameAFifoOrAFolderAreRefusedWithoutOpeningThem) {
    TempDir dir;
    TestGltf file = test::texturedTriangle();
    file.writeExternal(dir / "m.gltf");
    std::filesystem::remove(dir / "m.bin");
    ASSERT_EQ(::mkfifo((dir / "m.bin").c_str(), 0600), 0);
    // Opening the FIFO would block forever: refused on its type alone.
    EXPECT_HAS(errorOfFile(dir / "m.gltf"), "m.gltf: refuses to read 'm.bin': it is a FIFO, not a regular file");
    std::filesystem::remove(dir / "m.bin");
    std::filesystem::create_directory(dir / "m.bin");
    EXPECT_HAS(errorOfFile(dir / "m.gltf"), "m.gltf: refuses to read 'm.bin': it is a folder, not a regular file");
}

TEST(HostileFiles, AModelPathThatIsNotARegularFileIsRefusedWithoutOpeningIt) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo.gltf").c_str(), 0600), 0);
    EXPECT_EQ(errorOfFile(dir / "fifo.gltf"), (dir / "fifo.gltf").string() + ": is a FIFO, not a regular file");
    std::filesystem::create_directory(dir / "folder.gltf");
    EXPECT_EQ(errorOfFile(dir / "folder.gltf"), (dir / "folder.gltf").string() + ": is a folder, not a regular file");
    EXPECT_EQ(errorOfFile("/dev/null"), "/dev/null: is a character device, not a regular file");
}

TEST(HostileFiles, AMissingBufferIsReportedAsMissingNotAsOutsideTheFolder) {
    TempDir dir;
    test::texturedTriangle().writeExternal(dir / "t.gltf");
    std::filesystem::remove(dir / "t.bin");
    const std::string message = errorOfFile(dir / "t.gltf");
    EXPECT_HAS(message, "t.gltf: buffer 't.bin' does not exist (no such file in ");
    EXPECT_EQ(message.find("outside"), std::string::npos) << message;
}

TEST(HostileFiles, AMissingTextureImageIsDrawnUntexturedWithAWarningNamingIt) {
    TempDir dir;
    TestGltf file = test::texturedTriangle();
    file.json["images"] = {{{"uri", "missing.png"}}};
    file.writeEmbedded(dir / "t.gltf");
    const LoadedScene loaded = loadGltf(dir / "t.gltf");
    ASSERT_EQ(loaded.scene.materials.size(), 1u);
    EXPECT_EQ(loaded.scene.materials[0].baseColorTexture, -1);
    std::string all;
    for (const std::string& w : loaded.warnings) all += w + "\n";
    EXPECT_HAS(all, "image 0 ('missing.png') could not be read, so material 0 is drawn untextured");
    EXPECT_EQ(all.find("outside"), std::string::npos) << all;
}

TEST(HostileFiles, DataUrisAreDecodedOnceAndBrokenOnesNamed) {
    TempDir dir;
    // A buffer and an image as data URIs: decoded by shadelab, the same pixels as a file's.
    const std::string text = test::texturedWithImages({test::tinyPng()}, 0);
    const LoadedScene loaded = loadGltfFromMemory(bytesOf(text), "inline.gltf", dir.path());
    ASSERT_EQ(loaded.scene.images.size(), 1u);
    EXPECT_EQ(loaded.scene.images[0].at(0, 0).r, 255);
    ASSERT_EQ(loaded.scene.meshes.size(), 1u);
    EXPECT_EQ(loaded.scene.meshes[0].positions[1].x, 1.0f);
    nlohmann::json json = nlohmann::json::parse(text);
    json["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAA*";
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()), "hostile.glb: buffers[0].uri: its data is not valid base64");
    json["buffers"][0]["uri"] = "data:application/octet-stream,plain";
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()), "buffers[0].uri: a data URI that is not base64");
    // The same image as a data URI inside a GLB: its JSON chunk is rewritten, its BIN kept.
    TestGltf glb = test::texturedTriangle();
    std::vector<std::uint8_t> binary = glb.binaryBytes();
    const LoadedScene fromGlb = loadGltfFromMemory(binary, "inline.glb", dir.path());
    ASSERT_EQ(fromGlb.scene.images.size(), 1u);
    EXPECT_EQ(fromGlb.scene.images[0].at(0, 1).b, 255);
    EXPECT_EQ(fromGlb.scene.meshes[0].positions[2].y, 1.0f);
    // A byteLength that disagrees with the decoded data is still tinygltf's to refuse.
    json = nlohmann::json::parse(text);
    json["buffers"][0]["byteLength"] = json["buffers"][0]["byteLength"].get<int>() + 4;
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()), "not a valid glTF file");
}

} // namespace
} // namespace shadelab
