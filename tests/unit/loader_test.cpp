// glTF loading: hierarchy, accessor encodings (KHR_mesh_quantization, sparse), primitive
// modes, materials, cameras and lights, and the refusal of broken files.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/image_io.h"
#include "scene/gltf_loader.h"
#include "support/error_message.h"
#include "support/hostile_gltf.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

using test::TempDir;
using test::TestGltf;

constexpr int kFloat = 5126, kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123,
              kUInt = 5125;

// One triangle (0,0,0), (1,0,0), (0,1,0) facing +Z.
TestGltf triangleFile() {
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int mesh = file.addMesh({{"POSITION", positions}});
    file.setScene({file.addNode({{"mesh", mesh}})});
    return file;
}

std::string errorOf(const std::filesystem::path& path) {
    return test::errorMessageOf([&] { loadGltf(path); });
}

TEST(Loader, ReadsATriangleFromAnEmbeddedBuffer) {
    TempDir dir;
    triangleFile().writeEmbedded(dir / "t.gltf");
    const LoadedScene loaded = loadGltf(dir / "t.gltf");
    ASSERT_EQ(loaded.scene.meshes.size(), 1u);
    ASSERT_EQ(loaded.scene.instances.size(), 1u);
    const Mesh& mesh = loaded.scene.meshes[0];
    ASSERT_EQ(mesh.positions.size(), 3u);
    EXPECT_EQ(mesh.positions[1], vec3(1, 0, 0));
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2})); // non-indexed -> 0, 1, 2
    EXPECT_TRUE(mesh.normals.empty());
}

TEST(Loader, ReadsExternalAndBinaryFilesAlike) {
    TempDir dir;
    triangleFile().writeExternal(dir / "external.gltf");
    triangleFile().writeBinary(dir / "binary.glb");
    const Scene a = loadGltf(dir / "external.gltf").scene;
    const Scene b = loadGltf(dir / "binary.glb").scene;
    ASSERT_EQ(a.meshes.size(), 1u);
    ASSERT_EQ(b.meshes.size(), 1u);
    EXPECT_EQ(a.meshes[0].positions, b.meshes[0].positions);
}

TEST(Loader, ComposesTheNodeHierarchy) {
    TempDir dir;
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int mesh = file.addMesh({{"POSITION", positions}});
    // child: rotate 90 degrees about Z, then scale 2; parent: translate (10, 0, 0) by matrix.
    const int child = file.addNode({{"mesh", mesh},
                                    {"rotation", {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)}},
                                    {"scale", {2.0, 2.0, 2.0}}});
    const int parent = file.addNode(
        {{"children", {child}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1}}});
    file.setScene({parent});
    file.writeEmbedded(dir / "h.gltf");
    const Scene scene = loadGltf(dir / "h.gltf").scene;
    ASSERT_EQ(scene.instances.size(), 1u);
    // (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> translate (10, 2, 0)
    const dvec4 p = scene.instances[0].worldFromModel * dvec4(1, 0, 0, 1);
    EXPECT_NEAR(p.x, 10.0, 1e-12);
    EXPECT_NEAR(p.y, 2.0, 1e-12);
    EXPECT_NEAR(p.z, 0.0, 1e-12);
}

TEST(Loader, DecodesQuantizedAttributes) {
    TempDir dir;
    TestGltf file;
    file.json["extensionsUsed"] = {"KHR_mesh_quantization"};
    file.json["extensionsRequired"] = {"KHR_mesh_quantization"};
    // Positions as plain (not normalised) shorts, padded to 4-byte elements as glTF requires.
    const std::vector<std::int16_t> positions = {0, 0, 0, 0, 100, 0, 0, 0, 0, -50, 0, 0};
    const int p = file.addAccessor(file.addView(positions, 8), kShort, 3, "VEC3");
    file.json["accessors"][p]["min"] = {0, -50, 0};
    file.json["accessors"][p]["max"] = {100, 0, 0};
    // Normals as normalised bytes: 127 -> 1, -128 -> -1 (clamped), 0 -> 0.
    const std::vector<std::int8_t> normals = {0, 0, 127, 0, 0, 0, -128, 0, 127, 0, 0, 0};
    const int n = file.addAccessor(file.addView(normals, 4), kByte, 3, "VEC3", true);
    // Texture coordinates as normalised unsigned shorts: 65535 -> 1.
    const std::vector<std::uint16_t> uvs = {0, 65535, 32768, 0, 65535, 65535};
    const int t = file.addAccessor(file.addView(uvs), kUShort, 3, "VEC2", true);
    const int mesh = file.addMesh({{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}});
    file.setScene({file.addNode({{"mesh", mesh}})});
    file.writeEmbedded(dir / "q.gltf");

    const LoadedScene loaded = loadGltf(dir / "q.gltf");
    const Mesh& m = loaded.scene.meshes.at(0);
    EXPECT_EQ(m.positions[1], vec3(100, 0, 0));
    EXPECT_EQ(m.positions[2], vec3(0, -50, 0));
    EXPECT_EQ(m.normals[0], vec3(0, 0, 1));
    EXPECT_EQ(m.normals[1], vec3(0, 0, -1)); // -128 clamps to -1
    EXPECT_EQ(m.normals[2], vec3(1, 0, 0));
    EXPECT_FLOAT_EQ(m.texcoords[0][1].x, 32768.0f / 65535.0f);
    EXPECT_EQ(m.texcoords[0][2], vec2(1, 1));
    EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
}

TEST(Loader, AppliesSparseSubstitutions) {
    TempDir dir;
    TestGltf file;
    const int base = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
    const int indices = file.addView(std::vector<std::uint16_t>{1, 3});
    const int values = file.addView(std::vector<float>{5, 0, 0, 5, 5, 0});
    file.json["accessors"][base]["sparse"] = {
        {"count", 2},
        {"indices", {{"bufferView", indices}, {"componentType", kUShort}}},
        {"values", {{"bufferView", values}}}};
    file.json["accessors"][base]["max"] = {5, 5, 0};
    const int order = file.addAccessor(file.addView(std::vector<std::uint8_t>{0, 1, 2, 2, 1, 3}),
                                       kUByte, 6, "SCALAR");
    const int mesh = file.addMesh({{"POSITION", base}}, order);
    file.setScene({file.addNode({{"mesh", mesh}})});
    file.writeEmbedded(dir / "s.gltf");
    const Mesh m = loadGltf(dir / "s.gltf").scene.meshes.at(0);
    EXPECT_EQ(m.positions[0], vec3(0, 0, 0));
    EXPECT_EQ(m.positions[1], vec3(5, 0, 0)); // substituted
    EXPECT_EQ(m.positions[2], vec3(0, 1, 0));
    EXPECT_EQ(m.positions[3], vec3(5, 5, 0)); // substituted
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3}));
}

TEST(Loader, TurnsStripsAndFansIntoListsKeepingTheWinding) {
    TempDir dir;
    TestGltf file;
    const int p = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
    const int strip = file.addMesh({{"POSITION", p}}, -1, 5);
    const int fan = file.addMesh({{"POSITION", p}}, -1, 6);
    const int points = file.addMesh({{"POSITION", p}}, -1, 0);
    file.setScene({file.addNode({{"mesh", strip}}), file.addNode({{"mesh", fan}}),
                   file.addNode({{"mesh", points}})});
    file.writeEmbedded(dir / "m.gltf");
    const LoadedScene loaded = loadGltf(dir / "m.gltf");
    ASSERT_EQ(loaded.scene.meshes.size(), 2u); // the points are skipped...
    ASSERT_EQ(loaded.warnings.size(), 1u);     // ...with a warning naming them
    EXPECT_NE(loaded.warnings[0].find("mesh 2 primitive 0: points (mode 0) not drawn"),
              std::string::npos)
        << loaded.warnings[0];
    // strip 0 1 2 3 -> (0 1 2), (1 3 2); fan 0 1 2 3 -> (1 2 0), (2 3 0)
    EXPECT_EQ(loaded.scene.meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(loaded.scene.meshes[1].indices, (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0}));
}

TEST(Loader, ReadsMaterialsCamerasAndLights) {
    TempDir dir;
    TestGltf file = triangleFile();
    file.json["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1.0, 0.75}}}},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.3},
         {"doubleSided", true}}};
    file.json["meshes"][0]["primitives"][0]["material"] = 0;
    file.json["cameras"] = {{{"type", "perspective"},
                             {"perspective", {{"yfov", 0.5}, {"znear", 0.25}, {"zfar", 50.0}}}}};
    file.json["extensionsUsed"] = {"KHR_lights_punctual"};
    file.json["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"},
         {"color", {1.0, 0.5, 0.25}},
         {"intensity", 2.0},
         {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.4}}}}};
    file.addNode({{"camera", 0}, {"translation", {0.0, 0.0, 5.0}}});
    file.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}},
                  {"translation", {1.0, 2.0, 3.0}},
                  {"rotation", {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)}}}); // -Z -> -Y
    file.json["scenes"][0]["nodes"] = {0, 1, 2};
    file.writeEmbedded(dir / "mcl.gltf");

    const Scene scene = loadGltf(dir / "mcl.gltf").scene;
    ASSERT_EQ(scene.materials.size(), 1u);
    const Material& material = scene.materialOf(scene.meshes[0]);
    EXPECT_EQ(material.baseColorFactor, vec4(0.5f, 0.25f, 1.0f, 0.75f));
    EXPECT_EQ(material.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(material.alphaCutoff, 0.3f);
    EXPECT_TRUE(material.doubleSided);
    ASSERT_EQ(scene.cameras.size(), 1u);
    EXPECT_DOUBLE_EQ(scene.cameras[0].yfovRadians, 0.5);
    EXPECT_DOUBLE_EQ(scene.cameras[0].worldFromCamera[3][2], 5.0);
    ASSERT_EQ(scene.lights.size(), 1u);
    const Light& light = scene.lights[0];
    EXPECT_EQ(light.type, LightType::Spot);
    EXPECT_EQ(light.color, vec3(1.0f, 0.5f, 0.25f));
    EXPECT_FLOAT_EQ(light.intensity, 2.0f);
    EXPECT_EQ(light.positionWorld, dvec3(1, 2, 3));
    EXPECT_NEAR(light.directionWorld.y, -1.0, 1e-12);
    EXPECT_DOUBLE_EQ(light.outerConeRadians, 0.4);
}

TEST(Loader, DecodesAnEmbeddedTexture) {
    TempDir dir;
    Image checker(2, 2, {255, 0, 0, 255});
    checker.set(1, 0, {0, 0, 255, 255});
    writePng(dir / "c.png", checker);
    std::ifstream in(dir / "c.png", std::ios::binary);
    std::vector<std::uint8_t> png((std::istreambuf_iterator<char>(in)), {});

    TestGltf file = triangleFile();
    file.json["images"] = {{{"uri", "data:image/png;base64," + TestGltf::base64(png)}}};
    file.json["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}}};
    file.json["textures"] = {{{"source", 0}, {"sampler", 0}}};
    file.json["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    file.json["meshes"][0]["primitives"][0]["material"] = 0;
    file.writeEmbedded(dir / "tex.gltf");

    const Scene scene = loadGltf(dir / "tex.gltf").scene;
    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[0], checker);
    EXPECT_EQ(scene.materials[0].baseColorTexture, 0);
    EXPECT_EQ(scene.textures[0].sampler.magFilter, 9728);
    EXPECT_EQ(scene.textures[0].sampler.wrapS, 33071);
}

// --- broken files: one line naming the file and the problem -------------------------------

TEST(LoaderErrors, MissingFile) {
    const std::string message = errorOf("/nonexistent/model.gltf");
    EXPECT_EQ(message, "/nonexistent/model.gltf: no such file");
}

TEST(LoaderErrors, NotJson) {
    TempDir dir;
    std::ofstream(dir / "bad.gltf") << "{ this is not json";
    const std::string message = errorOf(dir / "bad.gltf");
    // Where and what, in shadelab's words: not nlohmann's "[json.exception.parse_error.101]
    // parse error at ...: syntax error while parsing object key - ...; last read: ..." text.
    EXPECT_EQ(message, (dir / "bad.gltf").string() +
                           ": not a valid glTF file: it is not JSON: line 1, column 4: "
                           "invalid literal")
        << message;
}

TEST(LoaderErrors, GltfOneIsNamedAsSuchWhateverTypeItsVersionHas) {
    TempDir dir;
    // collada2gltf's glTF 1.0 (Debian's CesiumMilkTruck): "version": 1, a number.
    std::ofstream(dir / "v1.gltf") << R"({"asset": {"version": 1}, "meshes": {}})";
    EXPECT_EQ(errorOf(dir / "v1.gltf"),
              (dir / "v1.gltf").string() +
                  ": /asset/version: glTF 1 (written as a number, as glTF 1.0 exporters "
                  "did): shadelab reads glTF 2.0");
    std::ofstream(dir / "v1s.gltf") << R"({"asset": {"version": "1.0"}})";
    EXPECT_EQ(errorOf(dir / "v1s.gltf"),
              (dir / "v1s.gltf").string() + ": /asset/version: glTF 1.0: shadelab reads glTF 2.0");
    // A number that is no glTF version at all stays a type error.
    std::ofstream(dir / "v2n.gltf") << R"({"asset": {"version": 2}})";
    EXPECT_NE(errorOf(dir / "v2n.gltf").find("/asset/version: must be a string"), std::string::npos)
        << errorOf(dir / "v2n.gltf");
}

TEST(Loader, WarnsOncePerUnsupportedExtensionNamingWhereItIsUsed) {
    TempDir dir;
    TestGltf file = test::texturedTriangle();
    // Three materials with KHR_texture_transform on their texture, as TextureTransformTest has
    // six: one warning for the file, not one per use and one more for extensionsUsed.
    nlohmann::json material = file.json["materials"][0];
    material["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform", {{"scale", {2, 2}}}}};
    file.json["materials"] = {material, material, material};
    file.json["extensionsUsed"] = {"KHR_texture_transform", "EXT_unheard_of"};
    file.writeEmbedded(dir / "tt.gltf");
    const std::vector<std::string> warnings = loadGltf(dir / "tt.gltf").warnings;
    ASSERT_EQ(warnings.size(), 2u) << ::testing::PrintToString(warnings);
    EXPECT_EQ(warnings[0], (dir / "tt.gltf").string() +
                               ": extension KHR_texture_transform is not supported, ignored "
                               "(on the base colour texture of materials 0, 1, 2)");
    EXPECT_EQ(warnings[1],
              (dir / "tt.gltf").string() + ": extension EXT_unheard_of is not supported, ignored");
}

TEST(LoaderErrors, MissingExternalBuffer) {
    TempDir dir;
    triangleFile().writeExternal(dir / "t.gltf");
    std::filesystem::remove(dir / "t.bin");
    const std::string message = errorOf(dir / "t.gltf");
    EXPECT_NE(message.find("t.bin"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(LoaderErrors, IndexOutOfRange) {
    TempDir dir;
    TestGltf file;
    const int p = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int order =
        file.addAccessor(file.addView(std::vector<std::uint32_t>{0, 1, 7}), kUInt, 3, "SCALAR");
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", p}}, order)}})});
    file.writeEmbedded(dir / "i.gltf");
    EXPECT_NE(errorOf(dir / "i.gltf").find("index 7 at position 2 is out of range (3 vertices)"),
              std::string::npos)
        << errorOf(dir / "i.gltf");
}

TEST(LoaderErrors, AccessorPastTheEndOfItsView) {
    TempDir dir;
    TestGltf file = triangleFile();
    file.json["accessors"][0]["count"] = 4; // the view holds 3 vec3s
    file.writeEmbedded(dir / "a.gltf");
    const std::string message = errorOf(dir / "a.gltf");
    EXPECT_NE(message.find("do not fit buffer view 0"), std::string::npos) << message;
}

TEST(LoaderErrors, CountBeyondTheMemoryBudgetIsRefusedBeforeAllocating) {
    TempDir dir;
    TestGltf file = triangleFile();
    file.json["accessors"][0]["count"] = 2147483648u;
    file.writeEmbedded(dir / "huge.gltf");
    const std::string message = errorOf(dir / "huge.gltf");
    EXPECT_NE(message.find("2147483648 elements is more than shadelab's limit"), std::string::npos)
        << message;
}

TEST(LoaderErrors, CycleInTheNodeGraph) {
    TempDir dir;
    TestGltf file = triangleFile();
    file.json["nodes"][0]["children"] = {1};
    file.addNode({{"children", {0}}});
    file.writeEmbedded(dir / "cycle.gltf");
    const std::string message = errorOf(dir / "cycle.gltf");
    EXPECT_NE(message.find("cycle"), std::string::npos) << message;
}

TEST(LoaderErrors, NonFinitePosition) {
    TempDir dir;
    TestGltf file;
    const int p = file.addFloats({0, 0, 0, INFINITY, 0, 0, 0, 1, 0}, "VEC3", 3);
    file.json["accessors"][p]["max"] = {1, 1, 0};
    file.setScene({file.addNode({{"mesh", file.addMesh({{"POSITION", p}})}})});
    file.writeEmbedded(dir / "inf.gltf");
    EXPECT_NE(errorOf(dir / "inf.gltf").find("POSITION 1 is not finite"), std::string::npos)
        << errorOf(dir / "inf.gltf");
}

TEST(LoaderErrors, UnsupportedRequiredExtension) {
    TempDir dir;
    TestGltf file = triangleFile();
    file.json["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    file.json["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    file.writeEmbedded(dir / "draco.gltf");
    EXPECT_NE(errorOf(dir / "draco.gltf").find("requires extension KHR_draco_mesh_compression"),
              std::string::npos);
}

TEST(LoaderErrors, ImageThatFailsToDecode) {
    TempDir dir;
    TestGltf file = test::texturedTriangle();
    const std::vector<std::uint8_t> garbage = {0x89, 'P', 'N', 'G', 1, 2, 3, 4, 5, 6, 7, 8};
    file.json["images"] = {{{"uri", "data:image/png;base64," + TestGltf::base64(garbage)}}};
    file.writeEmbedded(dir / "img.gltf");
    const std::string message = errorOf(dir / "img.gltf");
    EXPECT_NE(message.find("img.gltf: image 0"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // The same image, used by no drawn material, is never decoded: the file loads.
    file.json["meshes"][0]["primitives"][0].erase("material");
    file.writeEmbedded(dir / "unused.gltf");
    const LoadedScene loaded = loadGltf(dir / "unused.gltf");
    ASSERT_EQ(loaded.scene.images.size(), 1u);
    EXPECT_TRUE(loaded.scene.images[0].empty());
}

TEST(LoaderErrors, BufferUrisMayNotLeaveTheModelsFolder) {
    TempDir dir;
    std::filesystem::create_directory(dir / "model");
    TestGltf file = triangleFile();
    file.writeExternal(dir / "outside.gltf"); // writes outside.bin next to the model folder
    file.json["buffers"][0]["uri"] = "../outside.bin";
    std::ofstream(dir / "model" / "escape.gltf") << file.json.dump();
    const std::string message = errorOf(dir / "model" / "escape.gltf");
    EXPECT_NE(message.find("refuses to read '../outside.bin': it is outside the model's folder"),
              std::string::npos)
        << message;
    // The same buffer inside the folder loads: the refusal is about the path, nothing else.
    std::filesystem::copy_file(dir / "outside.bin", dir / "model" / "inside.bin");
    file.json["buffers"][0]["uri"] = "inside.bin";
    std::ofstream(dir / "model" / "inside.gltf") << file.json.dump();
    EXPECT_EQ(errorOf(dir / "model" / "inside.gltf"), "");
    // A symbolic link that leads out is refused too.
    std::filesystem::create_symlink(dir / "outside.bin", dir / "model" / "link.bin");
    file.json["buffers"][0]["uri"] = "link.bin";
    std::ofstream(dir / "model" / "link.gltf") << file.json.dump();
    EXPECT_NE(errorOf(dir / "model" / "link.gltf").find("outside the model's folder"),
              std::string::npos);
}

TEST(LoaderErrors, FilesBeyondTheMemoryBudgetAreNotRead) {
    TempDir dir;
    triangleFile().writeExternal(dir / "big.gltf");
    std::filesystem::resize_file(dir / "big.bin", std::uintmax_t{3} << 29); // sparse, 1.5 GiB
    const std::string message = errorOf(dir / "big.gltf");
    EXPECT_NE(message.find("more than shadelab's limit"), std::string::npos) << message;
}

TEST(LoaderErrors, SceneOptionOutOfRange) {
    TempDir dir;
    triangleFile().writeEmbedded(dir / "t.gltf");
    try {
        loadGltf(dir / "t.gltf", {.scene = 3});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--scene 3"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace shadelab
