#pragma once
// Hostile glTF inputs, built in memory, one function per class of attack: the unit tests load
// them, and the fuzzer's seed writer (tests/fuzz/fuzz_seeds.cpp) starts its corpus from them,
// so that each class is one mutation away from its neighbours.
#include <cstdint>
#include <string>
#include <vector>

#include <zlib.h>

#include "support/test_gltf.h"

namespace shadelab::test {

// A valid 1x2 RGBA PNG (orange over sky blue).
inline const std::vector<std::uint8_t>& tinyPng() {
    static const std::vector<std::uint8_t> png = {
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
        0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x99,
        0x81, 0xb6, 0x27, 0x00, 0x00, 0x00, 0x12, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8,
        0xdf, 0xc0, 0xf0, 0x9f, 0x81, 0xa1, 0xe1, 0xff, 0x7f, 0x00, 0x17, 0x78, 0x04, 0xfd, 0x4a,
        0xf9, 0x23, 0x37, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    return png;
}

// One textured triangle facing +Z.
inline TestGltf texturedTriangle() {
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uvs = file.addFloats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
    file.json["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    file.json["textures"] = {{{"source", 0}}};
    file.json["images"] = {{{"uri", "data:image/png;base64," + TestGltf::base64(tinyPng())}}};
    const int mesh = file.addMesh({{"POSITION", positions}, {"TEXCOORD_0", uvs}}, -1, -1, 0);
    file.setScene({file.addNode({{"mesh", mesh}})});
    return file;
}

// A .gltf whose asset.extras nest `depth` arrays deep, around a valid triangle.
inline std::string deeplyNestedExtras(int depth) {
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", positions}})}})});
    file.json["asset"]["extras"] = "NESTING";
    std::string text = file.embeddedText();
    const std::string nesting = std::string(static_cast<std::size_t>(depth), '[') +
                                std::string(static_cast<std::size_t>(depth), ']');
    text.replace(text.find("\"NESTING\""), 9, nesting);
    return text;
}

// A .glb whose BIN chunk header claims `extra` bytes more than the file holds, with a buffer
// that asks for all of them (tinygltf's own check forgets the chunk's 8-byte header).
inline std::vector<std::uint8_t> glbBinChunkPastTheFile(int extra = 8) {
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", positions}})}})});
    const std::size_t real = file.bytes().size();
    file.json["buffers"] = {{{"byteLength", real + static_cast<std::size_t>(extra)}}};
    std::vector<std::uint8_t> glb =
        TestGltf::glbFile(file.json.dump(), file.bytes(), static_cast<long long>(real) + extra);
    return glb;
}

// A .glb whose texture is a PNG in a buffer view of `byteOffset` and `byteLength` (which may
// run past the buffer: the view's bytes are the PNG when they are in range).
inline std::vector<std::uint8_t> glbImageView(std::uint64_t byteOffset, std::uint64_t byteLength) {
    TestGltf file = texturedTriangle();
    const int view = file.addView(tinyPng());
    auto& json = file.json;
    json["bufferViews"][view]["byteOffset"] =
        json["bufferViews"][view]["byteOffset"].get<std::uint64_t>() + byteOffset;
    json["bufferViews"][view]["byteLength"] = byteLength;
    json["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
    return file.binaryBytes();
}

// --- memory: a few kilobytes that ask for gigabytes (docs/hostile.md, "Memory") -------------

inline void pngChunk(std::vector<std::uint8_t>& png, const char* type,
                     const std::vector<std::uint8_t>& data) {
    const auto u32 = [&png](std::uint32_t v) {
        for (int shift = 24; shift >= 0; shift -= 8)
            png.push_back(static_cast<std::uint8_t>(v >> shift));
    };
    u32(static_cast<std::uint32_t>(data.size()));
    const std::size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    u32(static_cast<std::uint32_t>(
        ::crc32(0, png.data() + start, static_cast<uInt>(png.size() - start))));
}

// An RGBA PNG of `width` x `height` transparent black pixels: deflate makes 1 KB of it per
// MB of pixels, so a small file declares (and really holds) a huge image. With
// `headerOnly`, the image data is left out: the header alone says how large it is.
inline std::vector<std::uint8_t> zeroPng(std::uint32_t width, std::uint32_t height,
                                         bool headerOnly = false) {
    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    std::vector<std::uint8_t> header;
    for (std::uint32_t v : {width, height})
        for (int shift = 24; shift >= 0; shift -= 8)
            header.push_back(static_cast<std::uint8_t>(v >> shift));
    header.insert(header.end(), {8, 6, 0, 0, 0}); // 8 bits, RGBA
    pngChunk(png, "IHDR", header);
    std::vector<std::uint8_t> compressed;
    if (!headerOnly) {
        z_stream z{};
        deflateInit(&z, 9);
        const std::vector<std::uint8_t> row(std::size_t{width} * 4 + 1,
                                            0); // filter byte 0, then zeros
        std::vector<std::uint8_t> chunk(1 << 16);
        for (std::uint32_t y = 0; y <= height; ++y) {
            z.next_in = const_cast<Bytef*>(row.data());
            z.avail_in = y < height ? static_cast<uInt>(row.size()) : 0;
            const int flush = y < height ? Z_NO_FLUSH : Z_FINISH;
            do {
                z.next_out = chunk.data();
                z.avail_out = static_cast<uInt>(chunk.size());
                deflate(&z, flush);
                compressed.insert(compressed.end(), chunk.data(),
                                  chunk.data() + (chunk.size() - z.avail_out));
            } while (z.avail_out == 0);
        }
        deflateEnd(&z);
    }
    pngChunk(png, "IDAT", compressed);
    pngChunk(png, "IEND", {});
    return png;
}

// One triangle whose accessor claims `count` elements of a 48-byte view: refused by the range
// check, which must come before the allocation (2.2 GB were allocated first).
inline std::string accessorPastItsView(std::size_t count) {
    TestGltf file;
    const int view = file.addView(std::vector<float>(12, 0.0f));
    const int positions = file.addAccessor(view, 5126, count, "VEC3");
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", positions}})}})});
    return file.embeddedText();
}

// The same with a stride of 252 bytes over a short view.
inline std::string strideBeyondItsView(std::size_t count) {
    TestGltf file;
    const int view = file.addView(std::vector<float>(64, 0.0f), 252);
    const int positions = file.addAccessor(view, 5126, count, "VEC3");
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", positions}})}})});
    return file.embeddedText();
}

// `primitives` primitives, each a POSITION accessor of `count` zeros without a buffer view
// (legal: the spec fills it with zeros): 2 KB of JSON asking for count x 3 x primitives values.
inline std::string zeroAccessors(int primitives, std::size_t count) {
    TestGltf file;
    nlohmann::json list = nlohmann::json::array();
    for (int p = 0; p < primitives; ++p) {
        const int positions = file.addAccessor(-1, 5126, count, "VEC3");
        list.push_back({{"attributes", {{"POSITION", positions}}}});
    }
    file.json["meshes"] = {{{"primitives", list}}};
    file.setScene({file.addNode({{"mesh", 0}})});
    nlohmann::json json = nlohmann::json::parse(file.embeddedText());
    json.erase("buffers"); // no bytes at all: every accessor is zeros
    json.erase("bufferViews");
    return json.dump();
}

// A textured triangle whose images are the given PNGs as data URIs; with `drawnImage` >= 0 the
// material uses that image, otherwise no material uses any of them.
inline std::string texturedWithImages(const std::vector<std::vector<std::uint8_t>>& pngs,
                                      int drawnImage) {
    TestGltf file = texturedTriangle();
    file.json["images"] = nlohmann::json::array();
    for (const auto& png : pngs)
        file.json["images"].push_back({{"uri", "data:image/png;base64," + TestGltf::base64(png)}});
    if (drawnImage >= 0)
        file.json["textures"] = {{{"source", drawnImage}}};
    else
        file.json["meshes"][0]["primitives"][0].erase("material");
    return file.embeddedText();
}

// A valid triangle with an unused data-URI buffer of `megabytes` MiB: what reading a large
// file of data URIs costs, with nothing decoded from it.
inline std::string bigDataUri(std::size_t megabytes) {
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", positions}})}})});
    std::string text = file.embeddedText();
    nlohmann::json json = nlohmann::json::parse(text);
    std::vector<std::uint8_t> payload(megabytes << 20);
    for (std::size_t i = 0; i < payload.size(); ++i)
        payload[i] = static_cast<std::uint8_t>(i * 2654435761u >> 24);
    json["buffers"].push_back(
        {{"byteLength", payload.size()},
         {"uri", "data:application/octet-stream;base64," + TestGltf::base64(payload)}});
    return json.dump();
}

} // namespace shadelab::test
