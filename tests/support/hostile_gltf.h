#pragma once
// Hostile glTF inputs, built in memory, one function per class of attack: the unit tests load
// them, and the fuzzer's seed writer (tests/fuzz/fuzz_seeds.cpp) starts its corpus from them,
// so that each class is one mutation away from its neighbours.
#include <cstdint>
#include <string>
#include <vector>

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
    json["bufferViews"][view]["byteOffset"] = json["bufferViews"][view]["byteOffset"].get<std::uint64_t>() + byteOffset;
    json["bufferViews"][view]["byteLength"] = byteLength;
    json["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
    return file.binaryBytes();
}

} // namespace shadelab::test
