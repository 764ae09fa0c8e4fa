// Files that break the glTF specification are called broken, naming the JSON pointer of what
// is wrong (scene/gltf_schema.h), as Khronos' glTF-Validator reports it; cosmetic properties
// warn; cameras and transforms that would make no picture are refused; oddities warn.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/gltf_loader.h"
#include "support/error_message.h"
#include "support/hostile_gltf.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

using nlohmann::json;
using test::TempDir;
using test::TestGltf;

// A textured triangle with a camera node and a light, all valid: each test breaks one thing.
json validFile() {
    TestGltf file = test::texturedTriangle();
    json document = json::parse(file.embeddedText());
    document["cameras"] = {{{"type", "perspective"},
                            {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100.0}}}}};
    document["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 5}}});
    document["scenes"][0]["nodes"].push_back(1);
    document["extensionsUsed"] = {"KHR_lights_punctual"};
    document["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"intensity", 2.0}}};
    document["nodes"].push_back(
        {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {1, 1, 1}}});
    document["scenes"][0]["nodes"].push_back(2);
    return document;
}

std::string errorOf(const json& document) {
    TempDir dir;
    const std::string text = document.dump();
    return test::errorMessageOf([&] {
        loadGltfFromMemory({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()},
                           "m.gltf", dir.path());
    });
}

std::string warningsOf(const json& document) {
    TempDir dir;
    const std::string text = document.dump();
    const LoadedScene loaded = loadGltfFromMemory(
        {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "m.gltf", dir.path());
    std::string all;
    for (const std::string& w : loaded.warnings)
        all += w + "\n";
    return all;
}

TEST(GltfSchema, TheValidFileLoadsWithoutAWord) {
    EXPECT_EQ(errorOf(validFile()), "");
    EXPECT_EQ(warningsOf(validFile()), "");
}

TEST(GltfSchema, PropertiesOfTheWrongTypeAreRefusedWithTheirPointer) {
    json f = validFile();
    // an object where an array must be
    f["meshes"][0]["primitives"] = f["meshes"][0]["primitives"][0];
    EXPECT_EQ(errorOf(f), "m.gltf: /meshes/0/primitives: must be an array, is an object");
    f = validFile();
    f["materials"][0]["pbrMetallicRoughness"] = json::array();
    EXPECT_EQ(errorOf(f),
              "m.gltf: /materials/0/pbrMetallicRoughness: must be an object, is an array");
    f = validFile();
    f["nodes"][1]["scale"] = "2";
    EXPECT_EQ(errorOf(f), "m.gltf: /nodes/1/scale: must be an array of 3 numbers, is a string");
    f = validFile();
    f["accessors"][0]["count"] = 2.5;
    EXPECT_EQ(errorOf(f), "m.gltf: /accessors/0/count: must be an integer, is 2.5");
    f = validFile();
    f["materials"][0]["doubleSided"] = "yes";
    EXPECT_EQ(errorOf(f), "m.gltf: /materials/0/doubleSided: must be a boolean, is a string");
}

TEST(GltfSchema, IndicesThatPointAtNothingAreRefused) {
    json f = validFile();
    f["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -1;
    EXPECT_EQ(
        errorOf(f),
        "m.gltf: /materials/0/pbrMetallicRoughness/baseColorTexture/index: -1 is not an index "
        "into textures (1 element)");
    f = validFile();
    f.erase("scenes");
    EXPECT_EQ(errorOf(f), "m.gltf: /scene: 0 is not an index into scenes (0 elements)");
    f = validFile();
    f["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
    EXPECT_EQ(
        errorOf(f),
        "m.gltf: /meshes/0/primitives/0/attributes/POSITION: 7 is not an index into accessors "
        "(2 elements)");
}

TEST(GltfSchema, SkinsAndAnimationsAreCheckedThoughNotDrawn) {
    json f = validFile();
    json animation;
    animation["samplers"] = json::array({{{"input", 0}, {"output", 1}}});
    animation["channels"] =
        json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}});
    f["animations"] = json::array({animation});
    EXPECT_EQ(errorOf(f), "");
    f["animations"][0]["channels"][0]["target"]["path"] = "colour";
    EXPECT_EQ(errorOf(f), "m.gltf: /animations/0/channels/0/target/path: 'colour' is not one of "
                          "the values glTF allows");
    f = validFile();
    f["skins"] = {{{"joints", {0, 9}}}};
    EXPECT_EQ(errorOf(f), "m.gltf: /skins/0/joints/1: 9 is not an index into nodes (3 elements)");
}

TEST(GltfSchema, ABufferViewPastItsBuffersLengthIsRefusedWithItsPointer) {
    json f = validFile();
    f["bufferViews"][1]["byteLength"] = 4000;
    EXPECT_EQ(errorOf(f),
              "m.gltf: /bufferViews/1: bytes 36..4036 run past the end of buffer 0 (60 bytes)");
}

TEST(GltfSchema, ANameOfTheWrongTypeWarnsAndTheFileLoads) {
    json f = validFile();
    f["meshes"][0]["name"] = 42;
    EXPECT_EQ(errorOf(f), "");
    EXPECT_EQ(warningsOf(f), "m.gltf: /meshes/0/name: must be a string, is an integer; ignored\n");
}

TEST(GltfSchema, RequiredExtensionsAreCheckedBeforeAnythingElse) {
    json f = validFile();
    f["extensionsUsed"].push_back("KHR_draco_mesh_compression");
    f["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    f["accessors"][0].erase(
        "bufferView"); // what draco files look like: tinygltf said "invalid bufferView"
    f["accessors"][0]["count"] = "many";
    EXPECT_EQ(
        errorOf(f),
        "m.gltf: requires extension KHR_draco_mesh_compression, which shadelab does not support");
}

TEST(GltfSchema, GltfOneIsNamedAsSuch) {
    json f = validFile();
    f["asset"]["version"] = "1.0";
    EXPECT_EQ(errorOf(f), "m.gltf: /asset/version: glTF 1.0: shadelab reads glTF 2.0");
    f.erase("asset");
    f["techniques"] = json::object();
    EXPECT_EQ(errorOf(f),
              "m.gltf: /asset: missing, and the file looks like glTF 1.0: shadelab reads glTF 2.0");
}

TEST(GltfSchema, CamerasThatMakeNoPictureAreRefused) {
    const auto withPerspective = [](const char* key, double value) {
        json f = validFile();
        f["cameras"][0]["perspective"][key] = value;
        return errorOf(f);
    };
    EXPECT_EQ(withPerspective("yfov", 0.0),
              "m.gltf: /cameras/0/perspective/yfov: 0 is not an angle in (0, pi)");
    EXPECT_EQ(withPerspective("yfov", -0.8),
              "m.gltf: /cameras/0/perspective/yfov: -0.8 is not an angle in (0, pi)");
    EXPECT_EQ(withPerspective("znear", 0.0),
              "m.gltf: /cameras/0/perspective/znear: 0 must be greater than 0");
    EXPECT_EQ(withPerspective("zfar", 0.05),
              "m.gltf: /cameras/0/perspective/zfar: 0.05 must be greater than znear (0.1)");
    json f = validFile();
    f["cameras"][0] = {
        {"type", "orthographic"},
        {"orthographic", {{"xmag", 1.0}, {"ymag", 0.0}, {"znear", 0.1}, {"zfar", 10.0}}}};
    EXPECT_EQ(errorOf(f), "m.gltf: /cameras/0/orthographic/ymag: must not be 0");
    f = validFile();
    f["nodes"][1]["scale"] = {0.0, 0.0, 0.0};
    EXPECT_EQ(
        errorOf(f),
        "m.gltf: node 1: camera 0 is scaled to nothing (its transform's determinant is 0), so "
        "it would see no picture");
}

TEST(GltfSchema, TransformsBeyondFloatAreRefused) {
    json f = validFile();
    f["nodes"][0]["scale"] = {1e38, 1e38, 1e38};
    EXPECT_EQ(
        errorOf(f),
        "m.gltf: node 0: its transform reaches 1e+38, beyond what shadelab draws in float (at "
        "most 1e+18: squared, it must stay finite)");
    f = validFile();
    f["nodes"][0]["translation"] = {1e200, 0, 0};
    EXPECT_NE(errorOf(f).find("node 0: its transform reaches 1e+200"), std::string::npos)
        << errorOf(f);
    f = validFile();
    f["nodes"][0]["translation"] = {1e8, 0, 0}; // far, but drawn (the extremes suite's range)
    EXPECT_EQ(errorOf(f), "");
}

TEST(GltfSchema, OdditiesWarnNamingWhatIsOdd) {
    json f = validFile();
    f["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"] = -1.0;
    EXPECT_NE(
        warningsOf(f).find("/extensions/KHR_lights_punctual/lights/0/intensity: -1 is negative"),
        std::string::npos);
    f = validFile();
    f["extensions"]["KHR_lights_punctual"]["lights"][0]["type"] = "area";
    EXPECT_NE(warningsOf(f).find(
                  "/extensions/KHR_lights_punctual/lights/0/type: 'area' is not a light type glTF "
                  "knows; drawn as a point light"),
              std::string::npos);
    f = validFile();
    f["extensions"]["KHR_lights_punctual"]["lights"][0] = {
        {"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}};
    EXPECT_NE(warningsOf(f).find("innerConeAngle 0.6 is not less than outerConeAngle 0.5"),
              std::string::npos);
}

TEST(GltfSchema, SpareIndicesAndNonFiniteColoursWarn) {
    TempDir dir;
    TestGltf file;
    const int positions = file.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int colors =
        file.addFloats({1, 0, 0, 1, nan, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1}, "VEC4", 4);
    file.setScene(
        {file.addNode({{"mesh", file.addMesh({{"POSITION", positions}, {"COLOR_0", colors}})}})});
    const std::string text = file.embeddedText();
    const LoadedScene loaded = loadGltfFromMemory(
        {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "m.gltf", dir.path());
    std::string all;
    for (const std::string& w : loaded.warnings)
        all += w + "\n";
    EXPECT_NE(
        all.find("mesh 0 primitive 0: 4 vertices is not a multiple of 3; the last 1 are not drawn"),
        std::string::npos)
        << all;
    EXPECT_NE(all.find("mesh 0 primitive 0: 1 COLOR_0 values are NaN or infinite (the first at "
                       "vertex 1); drawn as 1"),
              std::string::npos)
        << all;
    ASSERT_EQ(loaded.scene.meshes.size(), 1u);
    EXPECT_EQ(loaded.scene.meshes[0].colors[1].r, 1.0f);
}

} // namespace
} // namespace shadelab
