#include "scene/gltf_scene_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <span>

#include <glm/gtc/quaternion.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_schema.h"

namespace shadelab {
namespace {

constexpr int kMaxNodeDepth = 1024;
// A world transform with an entry beyond this is refused: float's largest is 3.4e38, and the
// shaders square eye-space distances (1e18 squared is 1e36). The extremes suite draws scenes
// 1e8 from the origin.
constexpr double kMaxTransformEntry = 1e18;

class SceneBuilder {
public:
    // `inputBytes`: the model file and every file it made shadelab read (the budgets grow with it).
    SceneBuilder(const tinygltf::Model& model, std::string file, std::vector<std::string>& warnings,
                 std::uint64_t inputBytes)
        : model_(model), file_(std::move(file)), warnings_(warnings), inputBytes_(inputBytes),
          accessors_(model, file_, inputBytes), pixelsLeft_(decodedPixelBudget(inputBytes)) {}

    // `encoded`: the bytes of the images named by URI, by image index (ImageSink).
    Scene build(int sceneOption, std::vector<std::vector<std::uint8_t>> encoded);

private:
    template <typename... Args>
    [[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) const {
        failInFile(file_, format, std::forward<Args>(args)...);
    }
    template <typename... Args> void warn(fmt::format_string<Args...> format, Args&&... args) {
        warnings_.push_back(
            fmt::format("{}: {}", file_, fmt::format(format, std::forward<Args>(args)...)));
    }

    void convertMaterials(Scene& scene);
    void warnUnsupportedExtensions();
    void convertTextures(Scene& scene);

    void convertMeshes(Scene& scene);
    std::optional<Mesh> convertPrimitive(const Scene& scene, const tinygltf::Mesh& gltfMesh,
                                         const tinygltf::Primitive& primitive,
                                         const std::string& what);
    void readVertexAttributes(const tinygltf::Primitive& primitive, const std::string& what,
                              Mesh& mesh);
    bool isDrawnMode(int mode, const std::string& what);
    std::vector<vec3> readPositions(int accessor, const std::string& what);
    std::vector<vec4> readColors(int accessor, const std::string& what);
    void replaceNonFiniteColors(std::vector<vec4>& colors, const std::string& what);
    std::vector<std::uint32_t> readTriangleList(const tinygltf::Primitive& primitive, int mode,
                                                std::size_t vertexCount, const std::string& what);
    void assignMaterial(const Scene& scene, Mesh& mesh, int material, const std::string& what);
    void repairNormals(Mesh& mesh, const std::string& what);

    std::vector<int> rootNodes(int sceneOption);
    void placeNode(Scene& scene, int node, const dmat4& worldFromParent, int depth);
    void enterNode(int index, int depth);
    dmat4 checkedWorldFromNode(int index, const dmat4& worldFromParent);
    void placeMesh(Scene& scene, int index, const tinygltf::Node& node, const dmat4& worldFromNode);
    void placeCamera(Scene& scene, int index, const tinygltf::Node& node,
                     const dmat4& worldFromNode);
    void placeLight(Scene& scene, int index, const tinygltf::Node& node,
                    const dmat4& worldFromNode);

    void decodeDrawnImages(Scene& scene, std::vector<std::vector<std::uint8_t>> encoded);
    std::vector<bool> drawnMaterials(const Scene& scene) const;
    std::span<const std::uint8_t>
    encodedBytes(std::size_t i, const std::vector<std::vector<std::uint8_t>>& encoded,
                 const std::string& what) const;
    Image decodeWithinBudget(std::span<const std::uint8_t> bytes, const std::string& what);

    const tinygltf::Model& model_;
    std::string file_;
    std::vector<std::string>& warnings_;
    std::uint64_t inputBytes_;
    GltfAccessorReader accessors_; // charges the value budget
    std::uint64_t pixelsLeft_;     // decoded image pixels it may still ask for
    std::map<std::string, std::vector<std::size_t>> unsupportedOnTextures_; // extension: materials
    std::vector<std::vector<int>> meshPrimitives_; // glTF mesh -> shadelab meshes
    std::vector<bool> onPath_;                     // nodes on the current root-to-node path
    std::size_t lightsLeftOut_ = 0;                // lights placed past kMaxSceneLights
    std::vector<bool> placed_;
};

Sampler convertSampler(const tinygltf::Sampler& in) {
    Sampler out;
    if (in.magFilter > 0) out.magFilter = in.magFilter;
    if (in.minFilter > 0) out.minFilter = in.minFilter;
    out.wrapS = in.wrapS;
    out.wrapT = in.wrapT;
    return out;
}

void SceneBuilder::convertTextures(Scene& scene) {
    for (std::size_t i = 0; i < model_.textures.size(); ++i) {
        const tinygltf::Texture& in = model_.textures[i];
        Texture out;
        if (in.source >= 0 && in.source < static_cast<int>(model_.images.size()))
            out.image = in.source; // decoded later, if a drawn material uses it
        else
            warn("texture {}: has no image source, drawn untextured", i);
        if (in.sampler >= 0) {
            if (in.sampler >= static_cast<int>(model_.samplers.size()))
                fail("texture {}: sampler {} does not exist", i, in.sampler);
            out.sampler = convertSampler(model_.samplers[in.sampler]);
        }
        scene.textures.push_back(out);
    }
}

void SceneBuilder::convertMaterials(Scene& scene) {
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
        const tinygltf::Material& in = model_.materials[i];
        Material out;
        out.name = in.name;
        const auto& factor = in.pbrMetallicRoughness.baseColorFactor;
        if (factor.size() == 4)
            out.baseColorFactor =
                vec4(static_cast<float>(factor[0]), static_cast<float>(factor[1]),
                     static_cast<float>(factor[2]), static_cast<float>(factor[3]));
        const auto& texture = in.pbrMetallicRoughness.baseColorTexture;
        if (texture.index >= 0) {
            if (texture.index >= static_cast<int>(scene.textures.size()))
                fail("material {}: base colour texture {} does not exist", i, texture.index);
            if (scene.textures[texture.index].image >= 0) out.baseColorTexture = texture.index;
            if (texture.texCoord < 0 || texture.texCoord > 1) {
                warn("material {}: TEXCOORD_{} is not supported, drawn untextured", i,
                     texture.texCoord);
                out.baseColorTexture = -1;
            }
            out.baseColorTexCoord = std::clamp(texture.texCoord, 0, 1);
            for (const auto& [name, value] : texture.extensions)
                if (!isSupportedExtension(name)) unsupportedOnTextures_[name].push_back(i);
        }
        if (in.alphaMode == "MASK")
            out.alphaMode = AlphaMode::Mask;
        else if (in.alphaMode == "BLEND")
            out.alphaMode = AlphaMode::Blend;
        else if (!in.alphaMode.empty() && in.alphaMode != "OPAQUE")
            warn("material {}: unknown alphaMode '{}', drawn opaque", i, in.alphaMode);
        out.alphaCutoff = static_cast<float>(in.alphaCutoff);
        out.doubleSided = in.doubleSided;
        scene.materials.push_back(out);
    }
}

// Turns strips and fans into lists (glTF 2.0, 3.7.2.1): strip triangle i is
// {i, i + 1 + i%2, i + 2 - i%2}, fan triangle i is {i + 1, i + 2, 0}, which keeps the winding.
std::vector<std::uint32_t> toTriangleList(const std::vector<std::uint32_t>& v, int mode) {
    std::vector<std::uint32_t> out;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        out.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 3 * 3));
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < v.size(); ++i) {
            const std::size_t odd = i % 2;
            out.insert(out.end(), {v[i], v[i + 1 + odd], v[i + 2 - odd]});
        }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (std::size_t i = 0; i + 2 < v.size(); ++i)
            out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
    return out;
}

// The accessor of a primitive's attribute, -1 where it has none.
int attributeOf(const tinygltf::Primitive& primitive, const char* name) {
    auto it = primitive.attributes.find(name);
    return it == primitive.attributes.end() ? -1 : it->second;
}

template <typename V> std::vector<V> toVectors(const std::vector<float>& flat, int width) {
    std::vector<V> out(flat.size() / width);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < width; ++c)
            out[i][c] = flat[i * width + c];
    return out;
}

// A normal the shaders can normalise in float: finite, and a squared length that is neither 0
// (nor subnormal, which GPUs flush to 0) nor Inf. The shaders' guard (usableDirection) would
// otherwise give such a vertex ambient light only.
bool usableNormal(const vec3& n) {
    const float lengthSquared = n.x * n.x + n.y * n.y + n.z * n.z; // NaN for NaN or Inf - Inf
    return lengthSquared >= std::numeric_limits<float>::min() && !std::isinf(lengthSquared);
}

// glTF requires unit NORMALs; a zero, NaN or Inf one (an exporter's bug: BoxBadNormals) would
// make a dark spot where the file means a surface. Each such normal is replaced by the
// angle-weighted average of the face normals of the triangles that use that vertex (not
// welded by position, so a box's unshared face gets its own face normal back), with one
// warning per primitive. Non-unit finite normals are left as they are: the vertex shader
// normalises. POSITION is checked before this and refused when not finite.
void SceneBuilder::repairNormals(Mesh& mesh, const std::string& what) {
    std::vector<char> bad(mesh.normals.size(), 0);
    std::size_t badCount = 0, first = 0;
    for (std::size_t i = mesh.normals.size(); i-- > 0;)
        if (!usableNormal(mesh.normals[i])) {
            bad[i] = 1;
            ++badCount;
            first = i;
        }
    if (badCount == 0) return;
    std::vector<dvec3> sums(mesh.normals.size(), dvec3(0.0));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        if (!bad[v[0]] && !bad[v[1]] && !bad[v[2]]) continue;
        const dvec3 p[3] = {dvec3(mesh.positions[v[0]]), dvec3(mesh.positions[v[1]]),
                            dvec3(mesh.positions[v[2]])};
        const dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double length = glm::length(n);
        if (!(length > 0.0)) continue; // zero area: no direction to give
        for (int corner = 0; corner < 3; ++corner) {
            if (!bad[v[corner]]) continue;
            const dvec3 u = p[(corner + 1) % 3] - p[corner], w = p[(corner + 2) % 3] - p[corner];
            const double lu = glm::length(u), lw = glm::length(w);
            if (lu == 0.0 || lw == 0.0) continue;
            sums[v[corner]] +=
                (n / length) * std::acos(std::clamp(glm::dot(u, w) / (lu * lw), -1.0, 1.0));
        }
    }
    std::size_t left = 0;
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        if (!bad[i]) continue;
        const double length = glm::length(sums[i]);
        mesh.normals[i] = length > 0.0 ? vec3(sums[i] / length) : vec3(0.0f);
        left += !(length > 0.0);
    }
    warn(
        "{}: {} of {} NORMAL vectors are zero, NaN or infinite (the first: vertex {}); replaced by "
        "the average of their triangles' face normals{}",
        what, badCount, mesh.normals.size(), first,
        left ? fmt::format(" ({} in no triangle with an area stay zero: ambient light only)", left)
             : "");
}

void SceneBuilder::convertMeshes(Scene& scene) {
    meshPrimitives_.resize(model_.meshes.size());
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
        const tinygltf::Mesh& gltfMesh = model_.meshes[m];
        for (std::size_t p = 0; p < gltfMesh.primitives.size(); ++p) {
            const std::string what = fmt::format("mesh {} primitive {}", m, p);
            std::optional<Mesh> mesh =
                convertPrimitive(scene, gltfMesh, gltfMesh.primitives[p], what);
            if (!mesh) continue;
            meshPrimitives_[m].push_back(static_cast<int>(scene.meshes.size()));
            scene.meshes.push_back(std::move(*mesh));
        }
    }
}

// Empty where the primitive is not drawn (not triangles, no POSITION), with a warning.
std::optional<Mesh> SceneBuilder::convertPrimitive(const Scene& scene,
                                                   const tinygltf::Mesh& gltfMesh,
                                                   const tinygltf::Primitive& primitive,
                                                   const std::string& what) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (!isDrawnMode(mode, what)) return std::nullopt;
    const int positions = attributeOf(primitive, "POSITION");
    if (positions < 0) {
        warn("{}: has no POSITION, not drawn", what);
        return std::nullopt;
    }
    if (!primitive.targets.empty()) warn("{}: morph targets are not supported", what);
    if (attributeOf(primitive, "JOINTS_0") >= 0) warn("{}: skinning is not supported", what);

    Mesh mesh;
    mesh.name = gltfMesh.name.empty() ? what : gltfMesh.name;
    mesh.positions = readPositions(positions, what);
    readVertexAttributes(primitive, what, mesh);
    mesh.indices = readTriangleList(primitive, mode, mesh.positions.size(), what);
    if (!mesh.normals.empty()) repairNormals(mesh, what);
    assignMaterial(scene, mesh, primitive.material, what);
    return mesh;
}

// NORMAL, TEXCOORD_0 and _1 and COLOR_0 where the primitive has them, each with POSITION's
// count of elements.
void SceneBuilder::readVertexAttributes(const tinygltf::Primitive& primitive,
                                        const std::string& what, Mesh& mesh) {
    const std::size_t vertexCount = mesh.positions.size();
    const auto sameCount = [&](const auto& values, const char* name) {
        if (values.size() != vertexCount)
            fail("{}: {} has {} elements but POSITION has {}", what, name, values.size(),
                 vertexCount);
    };
    if (const int normals = attributeOf(primitive, "NORMAL"); normals >= 0) {
        mesh.normals = toVectors<vec3>(accessors_.readFloats(normals, 3, what + " NORMAL"), 3);
        sameCount(mesh.normals, "NORMAL");
    }
    for (int set = 0; set < 2; ++set) {
        const std::string name = fmt::format("TEXCOORD_{}", set);
        const int texcoords = attributeOf(primitive, name.c_str());
        if (texcoords < 0) continue;
        mesh.texcoords[set] =
            toVectors<vec2>(accessors_.readFloats(texcoords, 2, what + " " + name), 2);
        sameCount(mesh.texcoords[set], name.c_str());
    }
    if (const int colors = attributeOf(primitive, "COLOR_0"); colors >= 0) {
        mesh.colors = readColors(colors, what);
        sameCount(mesh.colors, "COLOR_0");
        replaceNonFiniteColors(mesh.colors, what);
    }
}

// shadelab shades triangles: points and lines are warned about and left out.
bool SceneBuilder::isDrawnMode(int mode, const std::string& what) {
    if (mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
        mode == TINYGLTF_MODE_TRIANGLE_FAN)
        return true;
    static const char* const kModeNames[] = {"points", "lines", "a line loop", "a line strip"};
    if (mode >= 0 && mode <= 3)
        warn("{}: {} (mode {}) not drawn: shadelab shades triangles", what, kModeNames[mode], mode);
    else
        warn("{}: unknown primitive mode {}, not drawn", what, mode);
    return false;
}

std::vector<vec3> SceneBuilder::readPositions(int accessor, const std::string& what) {
    std::vector<vec3> positions =
        toVectors<vec3>(accessors_.readFloats(accessor, 3, what + " POSITION"), 3);
    for (std::size_t i = 0; i < positions.size(); ++i)
        if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) ||
            !std::isfinite(positions[i].z))
            fail("{}: POSITION {} is not finite", what, i);
    return positions;
}

// COLOR_0 as RGBA: a VEC3 one gets alpha 1.
std::vector<vec4> SceneBuilder::readColors(int accessor, const std::string& what) {
    int width = 0;
    const std::vector<double> values = accessors_.readAccessor(accessor, width, what + " COLOR_0");
    if (width != 3 && width != 4)
        fail("{} COLOR_0: must be VEC3 or VEC4, has {} components", what, width);
    std::vector<vec4> colors(values.size() / width, vec4(1.0f));
    for (std::size_t i = 0; i < colors.size(); ++i)
        for (int c = 0; c < width; ++c)
            colors[i][c] = static_cast<float>(values[i * width + c]);
    return colors;
}

void SceneBuilder::replaceNonFiniteColors(std::vector<vec4>& colors, const std::string& what) {
    std::size_t nonFinite = 0, firstBad = 0;
    for (std::size_t i = colors.size(); i-- > 0;)
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(colors[i][c])) {
                colors[i][c] = 1.0f; // neutral: the material's colour stays
                ++nonFinite;
                firstBad = i;
            }
    if (nonFinite)
        warn("{}: {} COLOR_0 values are NaN or infinite (the first at vertex {}); drawn as 1", what,
             nonFinite, firstBad);
}

// The primitive's vertex order (its indices, or its vertices in order), each index checked
// against the vertex count, as a triangle list.
std::vector<std::uint32_t> SceneBuilder::readTriangleList(const tinygltf::Primitive& primitive,
                                                          int mode, std::size_t vertexCount,
                                                          const std::string& what) {
    std::vector<std::uint32_t> order;
    if (primitive.indices >= 0) {
        order = accessors_.readIndices(primitive.indices, what + " indices");
        for (std::size_t i = 0; i < order.size(); ++i)
            if (order[i] >= vertexCount)
                fail("{}: index {} at position {} is out of range ({} vertices)", what, order[i], i,
                     vertexCount);
    } else {
        order.resize(vertexCount);
        for (std::size_t i = 0; i < vertexCount; ++i)
            order[i] = static_cast<std::uint32_t>(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && order.size() % 3)
        warn("{}: {} {} is not a multiple of 3; the last {} are not drawn", what, order.size(),
             primitive.indices >= 0 ? "indices" : "vertices", order.size() % 3);
    return toTriangleList(order, mode);
}

void SceneBuilder::assignMaterial(const Scene& scene, Mesh& mesh, int material,
                                  const std::string& what) {
    if (material >= static_cast<int>(scene.materials.size()))
        fail("{}: material {} does not exist", what, material);
    mesh.material = material;
    const Material& used = scene.materialOf(mesh);
    if (used.baseColorTexture >= 0 && mesh.texcoords[used.baseColorTexCoord].empty())
        warn("{}: its material's texture reads TEXCOORD_{}, which it lacks", what,
             used.baseColorTexCoord);
}

dmat4 localTransform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        dmat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                m[c][r] = node.matrix[c * 4 + r]; // column-major, as GLM
        return m;
    }
    dmat4 m(1.0);
    if (node.translation.size() == 3)
        m = glm::translate(m, dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) // glTF stores x, y, z, w
        m *= glm::mat4_cast(glm::normalize(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])));
    if (node.scale.size() == 3)
        m = glm::scale(m, dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

bool isFinite(const dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

void SceneBuilder::placeNode(Scene& scene, int index, const dmat4& worldFromParent, int depth) {
    enterNode(index, depth);
    const tinygltf::Node& node = model_.nodes[index];
    const dmat4 worldFromNode = checkedWorldFromNode(index, worldFromParent);
    if (node.mesh >= 0) placeMesh(scene, index, node, worldFromNode);
    if (node.camera >= 0) placeCamera(scene, index, node, worldFromNode);
    placeLight(scene, index, node, worldFromNode);
    for (int child : node.children)
        placeNode(scene, child, worldFromNode, depth + 1);
    onPath_[index] = false;
}

// A node is placed once, on a path without cycles, not too deep.
void SceneBuilder::enterNode(int index, int depth) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size()))
        fail("node {} does not exist", index);
    if (onPath_[index]) fail("the node graph has a cycle through node {}", index);
    if (placed_[index]) fail("node {} has more than one parent", index);
    if (depth > kMaxNodeDepth) fail("the node hierarchy is deeper than {}", kMaxNodeDepth);
    onPath_[index] = true;
    placed_[index] = true;
}

dmat4 SceneBuilder::checkedWorldFromNode(int index, const dmat4& worldFromParent) {
    const dmat4 worldFromNode = worldFromParent * localTransform(model_.nodes[index]);
    if (!isFinite(worldFromNode)) fail("node {}: its transform is not finite", index);
    // Finite in double is not enough: GL draws in float, and lighting squares distances.
    double largest = 0.0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            largest = std::max(largest, std::fabs(worldFromNode[c][r]));
    if (largest > kMaxTransformEntry)
        fail("node {}: its transform reaches {:g}, beyond what shadelab draws in float (at most "
             "{:g}: "
             "squared, it must stay finite)",
             index, largest, kMaxTransformEntry);
    return worldFromNode;
}

void SceneBuilder::placeMesh(Scene& scene, int index, const tinygltf::Node& node,
                             const dmat4& worldFromNode) {
    if (node.mesh >= static_cast<int>(model_.meshes.size()))
        fail("node {}: mesh {} does not exist", index, node.mesh);
    if (node.skin >= 0) warn("node {}: skin ignored, drawn in its bind pose", index);
    for (int mesh : meshPrimitives_[node.mesh])
        scene.instances.push_back({mesh, worldFromNode});
}

void SceneBuilder::placeCamera(Scene& scene, int index, const tinygltf::Node& node,
                               const dmat4& worldFromNode) {
    if (node.camera >= static_cast<int>(model_.cameras.size()))
        fail("node {}: camera {} does not exist", index, node.camera);
    const tinygltf::Camera& in = model_.cameras[node.camera];
    // A camera scaled to nothing sees nothing (glTF cameras must not be scaled at all).
    if (const double det = glm::determinant(dmat3(worldFromNode)); !(std::fabs(det) > 1e-30))
        fail("node {}: camera {} is scaled to nothing (its transform's determinant is {:g}), "
             "so it "
             "would see no picture",
             index, node.camera, det);
    Camera camera;
    camera.name = in.name.empty() ? fmt::format("camera {}", node.camera) : in.name;
    camera.worldFromCamera = worldFromNode;
    if (in.type == "orthographic") {
        camera.perspective = false;
        camera.xmag = in.orthographic.xmag;
        camera.ymag = in.orthographic.ymag;
        camera.znear = in.orthographic.znear;
        camera.zfar = in.orthographic.zfar;
    } else {
        camera.yfovRadians = in.perspective.yfov;
        camera.znear = in.perspective.znear;
        if (in.perspective.zfar > 0.0) camera.zfar = in.perspective.zfar;
    }
    scene.cameras.push_back(camera);
}

// KHR_lights_punctual: the node's light, if it has one, up to kMaxSceneLights.
void SceneBuilder::placeLight(Scene& scene, int index, const tinygltf::Node& node,
                              const dmat4& worldFromNode) {
    const auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end()) return;
    const tinygltf::Value& ref = it->second.Get("light");
    const int light = ref.IsInt() ? ref.Get<int>() : -1;
    if (light < 0 || light >= static_cast<int>(model_.lights.size()))
        fail("node {}: KHR_lights_punctual light {} does not exist", index, light);
    const tinygltf::Light& in = model_.lights[light];
    Light out;
    out.name = in.name;
    if (in.type == "directional")
        out.type = LightType::Directional;
    else if (in.type == "spot")
        out.type = LightType::Spot;
    else
        out.type = LightType::Point;
    if (in.color.size() == 3)
        out.color = vec3(static_cast<float>(in.color[0]), static_cast<float>(in.color[1]),
                         static_cast<float>(in.color[2]));
    out.intensity = static_cast<float>(in.intensity);
    out.innerConeRadians = in.spot.innerConeAngle;
    out.outerConeRadians = in.spot.outerConeAngle;
    out.positionWorld = dvec3(worldFromNode * dvec4(0.0, 0.0, 0.0, 1.0));
    out.directionWorld = glm::normalize(dmat3(worldFromNode) * dvec3(0.0, 0.0, -1.0));
    if (scene.lights.size() < kMaxSceneLights)
        scene.lights.push_back(out);
    else
        ++lightsLeftOut_;
}

// Decodes the images that the drawn meshes' materials use, and only those: an image no drawn
// material needs costs nothing. An image in a buffer view is read only after the view is
// checked against its buffer. A texture whose image file is missing is drawn untextured, with
// a warning naming it; an image that is there but does not decode is refused.
void SceneBuilder::decodeDrawnImages(Scene& scene, std::vector<std::vector<std::uint8_t>> encoded) {
    scene.images.assign(model_.images.size(), Image{});
    const std::vector<bool> drawn = drawnMaterials(scene);
    std::vector<int> state(model_.images.size(), 0); // 0 not needed, 1 decoded, -1 missing
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        Material& material = scene.materials[m];
        if (!drawn[m] || material.baseColorTexture < 0) continue;
        const int index = scene.textures[static_cast<std::size_t>(material.baseColorTexture)].image;
        if (index < 0) continue;
        const auto i = static_cast<std::size_t>(index);
        if (state[i] == 0) {
            const std::string what = fmt::format("image {}", index);
            const std::span<const std::uint8_t> bytes = encodedBytes(i, encoded, what);
            if (bytes.empty()) {
                state[i] = -1;
                warn("{} ('{}') could not be read, so material {} is drawn untextured", what,
                     model_.images[i].uri, m);
            } else {
                scene.images[i] = decodeWithinBudget(bytes, what);
                state[i] = 1;
                if (i < encoded.size()) std::vector<std::uint8_t>().swap(encoded[i]);
            }
        }
        if (state[i] < 0) material.baseColorTexture = -1;
    }
    // Every texture a material still names has its pixels (the renderers rely on it).
    for (Material& material : scene.materials)
        if (material.baseColorTexture >= 0 &&
            scene
                .images[static_cast<std::size_t>(
                    scene.textures[static_cast<std::size_t>(material.baseColorTexture)].image)]
                .empty())
            material.baseColorTexture = -1;
}

// Per material, whether a placed instance draws it.
std::vector<bool> SceneBuilder::drawnMaterials(const Scene& scene) const {
    std::vector<bool> drawn(scene.materials.size(), false);
    for (const Instance& instance : scene.instances) {
        const int material = scene.meshes[static_cast<std::size_t>(instance.mesh)].material;
        if (material >= 0) drawn[static_cast<std::size_t>(material)] = true;
    }
    return drawn;
}

// Image i's encoded bytes: its buffer view's (checked first), or its file's; empty where its
// file could not be read.
std::span<const std::uint8_t>
SceneBuilder::encodedBytes(std::size_t i, const std::vector<std::vector<std::uint8_t>>& encoded,
                           const std::string& what) const {
    const tinygltf::Image& image = model_.images[i];
    if (image.bufferView >= 0) {
        accessors_.checkBufferRange(image.bufferView, 0, 1, 0, 1, what);
        const tinygltf::BufferView& view =
            model_.bufferViews[static_cast<std::size_t>(image.bufferView)];
        return {model_.buffers[static_cast<std::size_t>(view.buffer)].data.data() + view.byteOffset,
                view.byteLength};
    }
    if (i < encoded.size()) return encoded[i];
    return {};
}

// Its header read first: an image past the pixel budget is refused before it is decoded.
Image SceneBuilder::decodeWithinBudget(std::span<const std::uint8_t> bytes,
                                       const std::string& what) {
    const ImageHeader header = readImageHeader(bytes, fmt::format("{}: {}", file_, what));
    const std::uint64_t pixels =
        std::uint64_t{static_cast<unsigned>(header.width)} * static_cast<unsigned>(header.height);
    if (pixels > pixelsLeft_)
        fail("{}: {}x{} pixels, past shadelab's budget for the images of this file of "
             "{} "
             "pixels (2^24 + 16 per byte of its {} input bytes; docs/hostile.md)",
             what, header.width, header.height, decodedPixelBudget(inputBytes_), inputBytes_);
    pixelsLeft_ -= pixels;
    return decodeImage(bytes, fmt::format("{}: {}", file_, what));
}

// One warning per extension and file, however many objects use it (TextureTransformTest names
// KHR_texture_transform on six textures and in extensionsUsed: one line, naming the six).
// extensionsRequired was checked by the schema, before tinygltf read the file.
void SceneBuilder::warnUnsupportedExtensions() {
    std::vector<std::string> names;
    for (const std::string& name : model_.extensionsUsed)
        if (!isSupportedExtension(name) &&
            std::find(names.begin(), names.end(), name) == names.end())
            names.push_back(name);
    for (const auto& [name, materials] : unsupportedOnTextures_) // used without being declared
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    for (const std::string& name : names) {
        std::string where;
        if (const auto it = unsupportedOnTextures_.find(name); it != unsupportedOnTextures_.end()) {
            const std::vector<std::size_t>& materials = it->second;
            // a file with 10,000 materials gets a line, not a page
            constexpr std::size_t kListed = 8;
            std::string list;
            for (std::size_t k = 0; k < std::min(materials.size(), kListed); ++k)
                list += fmt::format("{}{}", k ? ", " : "", materials[k]);
            if (materials.size() > kListed)
                list += fmt::format(" and {} more", materials.size() - kListed);
            where = fmt::format(" (on the base colour texture of material{} {})",
                                materials.size() > 1 ? "s" : "", list);
        }
        warn("extension {} is not supported, ignored{}", name, where);
    }
}

// The nodes drawn: those of `--scene`, else of the file's default scene (or its first).
std::vector<int> SceneBuilder::rootNodes(int sceneOption) {
    std::vector<int> roots;
    if (sceneOption >= 0) {
        if (sceneOption >= static_cast<int>(model_.scenes.size()))
            throw Error("--scene {}: {} has {} scene(s)", sceneOption, file_, model_.scenes.size());
        roots = model_.scenes[sceneOption].nodes;
    } else if (!model_.scenes.empty()) {
        const int chosen =
            model_.defaultScene >= 0 && model_.defaultScene < static_cast<int>(model_.scenes.size())
                ? model_.defaultScene
                : 0;
        roots = model_.scenes[chosen].nodes;
    } else {
        // No scene: draw every node that is nobody's child (glTF allows files without scenes).
        std::vector<bool> isChild(model_.nodes.size(), false);
        for (const auto& node : model_.nodes)
            for (int child : node.children)
                if (child >= 0 && child < static_cast<int>(isChild.size())) isChild[child] = true;
        for (std::size_t i = 0; i < model_.nodes.size(); ++i)
            if (!isChild[i]) roots.push_back(static_cast<int>(i));
        if (!model_.nodes.empty()) warn("has no scene; drawing its {} root node(s)", roots.size());
    }
    return roots;
}

Scene SceneBuilder::build(int sceneOption, std::vector<std::vector<std::uint8_t>> encoded) {
    Scene scene;
    convertTextures(scene);
    convertMaterials(scene);
    warnUnsupportedExtensions();
    convertMeshes(scene);

    onPath_.assign(model_.nodes.size(), false);
    placed_.assign(model_.nodes.size(), false);
    for (int root : rootNodes(sceneOption))
        placeNode(scene, root, dmat4(1.0), 0);
    if (lightsLeftOut_ > 0)
        warn("places {} lights; drawn with the first {} (each light is a uniform of every shader), "
             "{} left out",
             kMaxSceneLights + lightsLeftOut_, kMaxSceneLights, lightsLeftOut_);
    if (scene.instances.empty()) warn("the scene has no triangles to draw");
    decodeDrawnImages(scene, std::move(encoded));
    return scene;
}

} // namespace

LoadedScene buildGltfScene(GltfDocument document, const std::string& file,
                           const GltfLoadOptions& options) {
    LoadedScene result;
    result.warnings = std::move(document.warnings);
    SceneBuilder builder(document.model, file, result.warnings, document.bytesRead);
    result.scene = builder.build(options.scene, std::move(document.encodedImages));
    return result;
}

} // namespace shadelab
