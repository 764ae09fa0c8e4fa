// shadelab-make-assets OUTDIR: writes the committed test models (assets/*.gltf, *.bin and the
// plane's checker texture) from app/scene/procedural, so where they come from is on record
// and they can be made again byte for byte.
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image.h"
#include "core/image_io.h"
#include "scene/procedural.h"
#include "scene/procedural_scene.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;
// Keys in the order written, so the files read top-down like the glTF spec's examples.
using Json = nlohmann::ordered_json;

// The .bin holds raw little-endian values, which is what glTF requires.
static_assert(std::endian::native == std::endian::little);

// glTF's (that is, GL's) enums.
constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
constexpr int kLinear = 9729;
constexpr int kLinearMipmapLinear = 9987;
constexpr int kRepeat = 10497;

const std::string kCheckerImage = "plane-checker.png";

struct Asset {
    std::string baseName; // sphere -> sphere.gltf + sphere.bin
    Mesh mesh;
    std::array<double, 4> baseColorFactor; // written as given, not rounded through float
    bool checkerTexture = false;
};

// The buffer and its views as they grow, one view per attribute.
class BufferBuilder {
public:
    // Appends a tightly packed array and returns its bufferView's index.
    template <typename T> int addView(const std::vector<T>& values, int target, Json& bufferViews) {
        // Every view starts 4-byte aligned, enough for any component type.
        while (bytes_.size() % 4 != 0)
            bytes_.push_back(0);
        const std::size_t offset = bytes_.size();
        const std::size_t length = values.size() * sizeof(T);
        bytes_.resize(offset + length);
        if (length > 0) std::memcpy(bytes_.data() + offset, values.data(), length);
        bufferViews.push_back(Json{
            {"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}, {"target", target}});
        return static_cast<int>(bufferViews.size()) - 1;
    }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

private:
    std::vector<std::uint8_t> bytes_;
};

Json floats(std::initializer_list<float> values) {
    Json array = Json::array();
    for (float value : values)
        array.push_back(static_cast<double>(value));
    return array;
}

// The asset's buffer with its views and their accessors, as they grow.
struct GltfBuffers {
    Json bufferViews = Json::array();
    Json accessors = Json::array();
    BufferBuilder buffer;

    // Appends an accessor and returns its index.
    int addAccessor(int view, int componentType, std::size_t count, const char* type) {
        accessors.push_back(Json{{"bufferView", view},
                                 {"componentType", componentType},
                                 {"count", count},
                                 {"type", type}});
        return static_cast<int>(accessors.size()) - 1;
    }
};

// The accessors' indices of the one primitive.
struct PrimitiveAccessors {
    int position, normal, texcoord, indices;
};

// POSITION must carry its bounds (glTF 2.0, 3.6.2.4).
int addPositions(GltfBuffers& buffers, const Mesh& mesh) {
    vec3 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
    for (const vec3& p : mesh.positions) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const int position = buffers.addAccessor(
        buffers.buffer.addView(mesh.positions, kArrayBuffer, buffers.bufferViews), kFloat,
        mesh.positions.size(), "VEC3");
    buffers.accessors[static_cast<std::size_t>(position)]["min"] = floats({low.x, low.y, low.z});
    buffers.accessors[static_cast<std::size_t>(position)]["max"] = floats({high.x, high.y, high.z});
    return position;
}

// 16-bit indices where every vertex fits, else 32-bit.
int addIndices(GltfBuffers& buffers, const Mesh& mesh) {
    if (mesh.positions.size() <= std::numeric_limits<std::uint16_t>::max()) {
        std::vector<std::uint16_t> narrow(mesh.indices.begin(), mesh.indices.end());
        return buffers.addAccessor(
            buffers.buffer.addView(narrow, kElementArrayBuffer, buffers.bufferViews),
            kUnsignedShort, narrow.size(), "SCALAR");
    }
    return buffers.addAccessor(
        buffers.buffer.addView(mesh.indices, kElementArrayBuffer, buffers.bufferViews),
        kUnsignedInt, mesh.indices.size(), "SCALAR");
}

// The mesh's attributes and indices into the buffer, in this order.
PrimitiveAccessors addMeshData(GltfBuffers& buffers, const Mesh& mesh) {
    const std::size_t vertexCount = mesh.positions.size();
    PrimitiveAccessors primitive{};
    primitive.position = addPositions(buffers, mesh);
    primitive.normal =
        buffers.addAccessor(buffers.buffer.addView(mesh.normals, kArrayBuffer, buffers.bufferViews),
                            kFloat, vertexCount, "VEC3");
    primitive.texcoord = buffers.addAccessor(
        buffers.buffer.addView(mesh.texcoords[0], kArrayBuffer, buffers.bufferViews), kFloat,
        vertexCount, "VEC2");
    primitive.indices = addIndices(buffers, mesh);
    return primitive;
}

Json pbrMaterial(const Asset& asset) {
    Json pbr{{"baseColorFactor", asset.baseColorFactor},
             // Dielectric: glTF's default metallicFactor of 1 would look black in a PBR viewer.
             {"metallicFactor", 0.0},
             {"roughnessFactor", 0.5}};
    if (asset.checkerTexture) pbr["baseColorTexture"] = Json{{"index", 0}};
    return pbr;
}

// The scene, its node, mesh and material; the buffers are added after.
Json gltfDocument(const Asset& asset, const PrimitiveAccessors& primitive) {
    return Json{
        {"asset", {{"version", "2.0"}, {"generator", "shadelab-make-assets"}}},
        {"scene", 0},
        {"scenes", Json::array({Json{{"name", asset.baseName}, {"nodes", {0}}}})},
        {"nodes", Json::array({Json{{"name", asset.baseName}, {"mesh", 0}}})},
        {"meshes",
         Json::array({Json{{"name", asset.mesh.name},
                           {"primitives", Json::array({Json{{"attributes",
                                                             {{"POSITION", primitive.position},
                                                              {"NORMAL", primitive.normal},
                                                              {"TEXCOORD_0", primitive.texcoord}}},
                                                            {"indices", primitive.indices},
                                                            {"material", 0},
                                                            {"mode", kTriangles}}})}}})},
        {"materials", Json::array({Json{{"name", asset.baseName},
                                        {"pbrMetallicRoughness", pbrMaterial(asset)}}})},
    };
}

void addCheckerTexture(Json& gltf) {
    gltf["textures"] = Json::array({Json{{"sampler", 0}, {"source", 0}}});
    gltf["images"] = Json::array({Json{{"uri", kCheckerImage}}});
    gltf["samplers"] = Json::array({Json{{"magFilter", kLinear},
                                         {"minFilter", kLinearMipmapLinear},
                                         {"wrapS", kRepeat},
                                         {"wrapT", kRepeat}}});
}

void addBuffers(Json& gltf, const GltfBuffers& buffers, const std::string& binName) {
    gltf["buffers"] =
        Json::array({Json{{"uri", binName}, {"byteLength", buffers.buffer.bytes().size()}}});
    gltf["bufferViews"] = buffers.bufferViews;
    gltf["accessors"] = buffers.accessors;
}

void writeBin(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
    writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// Writes OUTDIR/<baseName>.gltf and .bin.
void writeAsset(const fs::path& outDir, const Asset& asset) {
    GltfBuffers buffers;
    const PrimitiveAccessors primitive = addMeshData(buffers, asset.mesh);
    Json gltf = gltfDocument(asset, primitive);
    if (asset.checkerTexture) addCheckerTexture(gltf);
    const std::string binName = asset.baseName + ".bin";
    addBuffers(gltf, buffers, binName);

    writeBin(outDir / binName, buffers.buffer.bytes());
    const std::string text = gltf.dump(2) + "\n";
    writeFileAtomically(outDir / (asset.baseName + ".gltf"), text);
}

constexpr const char* kUsage =
    "usage: shadelab-make-assets OUTDIR\n"
    "       shadelab-make-assets --procedural SPEC [--procedural SPEC ...] OUTDIR\n"
    "the first writes the shipped assets; the second each SPEC's mesh (as render --procedural\n"
    "SPEC draws it: sphere:1024, teapot:64) as a file, OUTDIR/sphere-1024.gltf: the mesh with\n"
    "no procedural layout, what --mode auto sees of a file's mesh\n";

// --procedural SPEC: the spec's mesh written as a file, named after it.
void writeProcedural(const fs::path& outDir, const std::string& spec) {
    Scene scene = proceduralScene(spec); // refuses a spec it does not take, in one line
    const vec4 colour = scene.materialOf(scene.meshes[0]).baseColorFactor;
    std::string name = spec;
    std::replace(name.begin(), name.end(), ':', '-');
    writeAsset(outDir,
               {name, std::move(scene.meshes[0]), {colour.r, colour.g, colour.b, colour.a}});
}

int run(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    std::vector<std::string> specs;
    std::size_t i = 0;
    for (; i + 1 < args.size() && args[i] == "--procedural"; i += 2)
        specs.push_back(args[i + 1]);
    if (i + 1 != args.size() || args.back().starts_with("-")) {
        std::fputs(kUsage, stderr);
        return 1;
    }
    const fs::path outDir = args.back();
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) throw Error("{}: cannot create folder: {}", outDir.string(), ec.message());
    if (!specs.empty()) {
        for (const std::string& spec : specs)
            writeProcedural(outDir, spec);
        return 0;
    }

    const std::array<Asset, 5> assets{{
        // Deliberately coarse: Gouraud shading visibly misses the highlight between vertices.
        {"sphere", procedural::uvSphere(16, 8), {0.9, 0.45, 0.2, 1.0}},
        {"cube", procedural::cube(1.0f), {0.3, 0.6, 0.9, 1.0}},
        {"torus", procedural::torus(48, 24, 1.0f, 0.35f), {0.4, 0.8, 0.4, 1.0}},
        {"plane", procedural::plane(8, 2.0f), {1.0, 1.0, 1.0, 1.0}, true},
        {"teapot", procedural::teapot(8), {0.85, 0.85, 0.8, 1.0}},
    }};
    writePng(outDir / kCheckerImage, procedural::checkerboard());
    for (const Asset& asset : assets)
        writeAsset(outDir, asset);
    return 0;
}

} // namespace
} // namespace shadelab

int main(int argc, char** argv) {
    try {
        return shadelab::run(argc, argv);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "shadelab-make-assets: %s\n", error.what());
        return 1;
    }
}
