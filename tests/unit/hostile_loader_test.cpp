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
#include "support/error_message.h"
#include "support/hostile_gltf.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

using test::TempDir;
using test::TestGltf;

std::string errorOfBytes(const std::vector<std::uint8_t>& bytes,
                         const std::filesystem::path& folder) {
    return test::errorMessageOf([&] { loadGltfFromMemory(bytes, "hostile.glb", folder); });
}

std::vector<std::uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

std::string errorOfFile(const std::filesystem::path& path) {
    return test::errorMessageOf([&] { loadGltf(path); });
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(HostileFiles, JsonNestedBeyondTheLimitIsRefusedBeforeTinygltfRecursesIntoIt) {
    TempDir dir;
    // 20,000 levels overflowed tinygltf's recursive conversion (a 40 KB file).
    const std::string message = errorOfBytes(bytesOf(test::deeplyNestedExtras(20000)), dir.path());
    EXPECT_HAS(
        message,
        "hostile.glb: not a valid glTF file: its JSON nests deeper than shadelab's limit of 256");
    // Below the limit the same file loads: the check is about depth, nothing else.
    EXPECT_EQ(errorOfBytes(bytesOf(test::deeplyNestedExtras(200)), dir.path()), "");
}

TEST(HostileFiles, TextThatIsNotJsonIsNamedSo) {
    TempDir dir;
    const std::string message =
        errorOfBytes(bytesOf("{\"asset\": {\"version\": \"2.0\"}, oops}"), dir.path());
    // Where (as an editor counts) and what, not nlohmann's "[json.exception.parse_error.101] ..."
    EXPECT_EQ(
        message,
        "hostile.glb: not a valid glTF file: it is not JSON: line 1, column 31: invalid literal");
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // A number past a double's range is nlohmann's out_of_range, not a parse_error: refused
    // the same way (the fuzz test found it terminating the process).
    EXPECT_EQ(
        errorOfBytes(bytesOf("{\"asset\": {\"version\": \"2.0\"}, \"x\": -3e2583}"), dir.path()),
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
    EXPECT_EQ(errorOfBytes(test::glbImageView(std::uint64_t{1} << 40, test::tinyPng().size()),
                           dir.path()),
              "hostile.glb: /bufferViews/2: bytes 1099511627836..1099511627911 run past the end of "
              "buffer 0 (135 bytes)");
    EXPECT_EQ(
        errorOfBytes(test::glbImageView(0, test::tinyPng().size() + 4096), dir.path()),
        "hostile.glb: /bufferViews/2: bytes 60..4231 run past the end of buffer 0 (135 bytes)");
    // In range, the same view decodes: orange over sky blue.
    const LoadedScene loaded =
        loadGltfFromMemory(test::glbImageView(0, test::tinyPng().size()), "ok.glb", dir.path());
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
    EXPECT_HAS(errorOfFile(dir / "m.gltf"),
               "m.gltf: refuses to read 'm.bin': it is a FIFO, not a regular file");
    std::filesystem::remove(dir / "m.bin");
    std::filesystem::create_directory(dir / "m.bin");
    EXPECT_HAS(errorOfFile(dir / "m.gltf"),
               "m.gltf: refuses to read 'm.bin': it is a folder, not a regular file");
}

TEST(HostileFiles, AModelPathThatIsNotARegularFileIsRefusedWithoutOpeningIt) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo.gltf").c_str(), 0600), 0);
    EXPECT_EQ(errorOfFile(dir / "fifo.gltf"),
              (dir / "fifo.gltf").string() + ": is a FIFO, not a regular file");
    std::filesystem::create_directory(dir / "folder.gltf");
    EXPECT_EQ(errorOfFile(dir / "folder.gltf"),
              (dir / "folder.gltf").string() + ": is a folder, not a regular file");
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
    for (const std::string& w : loaded.warnings)
        all += w + "\n";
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
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()),
               "hostile.glb: buffers[0].uri: its data is not valid base64");
    json["buffers"][0]["uri"] = "data:application/octet-stream,plain";
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()),
               "buffers[0].uri: a data URI that is not base64");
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

TEST(HostileFiles, LargeDataUrisAreDecodedFromTheTextItselfAndPositionsStayTheFiles) {
    TempDir dir;
    // A buffer of 96 KiB as a data URI: decoded before the JSON is parsed, so the text is never
    // held again by the parser (docs/hostile.md, "Memory"); the same scene as the small one.
    const std::string small = test::texturedWithImages({test::tinyPng()}, 0);
    nlohmann::json json = nlohmann::json::parse(small);
    const std::string prefix = "data:application/octet-stream;base64,";
    std::string uri = json["buffers"][0]["uri"].get<std::string>();
    std::vector<std::uint8_t> data;
    {
        // The buffer's bytes, then zeros to 96 KiB (no accessor reads them).
        const std::string encoded = uri.substr(prefix.size());
        const LoadedScene reference = loadGltfFromMemory(bytesOf(small), "small.gltf", dir.path());
        ASSERT_EQ(reference.scene.meshes.size(), 1u);
        static const std::string alphabet =
            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::uint32_t bits = 0;
        int count = 0;
        for (char c : encoded) {
            if (c == '=') break;
            bits = bits << 6 | static_cast<std::uint32_t>(alphabet.find(c));
            if (++count == 4) {
                data.insert(data.end(), {std::uint8_t(bits >> 16), std::uint8_t(bits >> 8),
                                         std::uint8_t(bits)});
                bits = 0, count = 0;
            }
        }
        if (count == 2) data.push_back(std::uint8_t(bits >> 4));
        if (count == 3)
            data.insert(data.end(), {std::uint8_t(bits >> 10), std::uint8_t(bits >> 2)});
    }
    data.resize(96u << 10, 0);
    json["buffers"][0]["byteLength"] = data.size();
    json["buffers"][0]["uri"] = prefix + TestGltf::base64(data);
    const std::string large = json.dump(2);
    const LoadedScene loaded = loadGltfFromMemory(bytesOf(large), "large.gltf", dir.path());
    ASSERT_EQ(loaded.scene.meshes.size(), 1u);
    EXPECT_EQ(loaded.scene.meshes[0].positions[1].x, 1.0f);
    ASSERT_EQ(loaded.scene.images.size(), 1u);
    EXPECT_EQ(loaded.scene.images[0].at(0, 0).r, 255);
    // A mistake after the lifted URI is placed in the file's own text: nlohmann's own line and
    // column for the same text.
    const std::string broken = large.substr(0, large.rfind('}')) + ", oops}";
    std::string expected;
    try {
        const nlohmann::json parsed = nlohmann::json::parse(broken); // throws, as a file's would
        static_cast<void>(parsed);
    } catch (const nlohmann::json::parse_error& e) {
        const std::string what = e.what();
        expected = what.substr(what.find(" at ") + 4,
                               what.find(':', what.find(" at ")) - what.find(" at ") - 4);
    }
    ASSERT_FALSE(expected.empty());
    EXPECT_HAS(errorOfBytes(bytesOf(broken), dir.path()),
               "it is not JSON: " + expected + ": invalid literal");
    // One line holding the URI and the mistake: the column counts the URI's bytes.
    const std::string oneLine = json.dump();
    const std::string brokenLine = oneLine.substr(0, oneLine.size() - 1) + ", oops}";
    EXPECT_HAS(errorOfBytes(bytesOf(brokenLine), dir.path()),
               fmt::format("it is not JSON: line 1, column {}: invalid literal",
                           brokenLine.find("oops") + 1));
    // Broken base64 in a large URI is still named by its buffer.
    json["buffers"][0]["uri"] = prefix + std::string(100000, 'A') + "*";
    EXPECT_HAS(errorOfBytes(bytesOf(json.dump()), dir.path()),
               "buffers[0].uri: its data is not valid base64");
    // In a GLB, the BIN chunk moves up behind the shortened JSON chunk and is read as before.
    TestGltf glb = test::texturedTriangle();
    const LoadedScene plainGlb = loadGltfFromMemory(glb.binaryBytes(), "plain.glb", dir.path());
    glb.json["buffers"].push_back(
        {{"byteLength", data.size()}, {"uri", prefix + TestGltf::base64(data)}});
    const LoadedScene fromGlb = loadGltfFromMemory(TestGltf::glbFile(glb.json.dump(), glb.bytes()),
                                                   "large.glb", dir.path());
    ASSERT_EQ(fromGlb.scene.meshes.size(), 1u);
    EXPECT_EQ(fromGlb.scene.meshes[0].positions, plainGlb.scene.meshes[0].positions);
    ASSERT_EQ(fromGlb.scene.images.size(), 1u);
    EXPECT_EQ(fromGlb.scene.images[0].at(0, 1).b, 255);
}

} // namespace
} // namespace shadelab
