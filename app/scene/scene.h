#pragma once
// The scene as every renderer sees it, independent of glTF and of GL: triangle meshes in
// model space, placed in world space by instances, with materials, textures, cameras and
// lights. Data flows one way: file -> Scene -> renderer -> Image.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "scene/analytic.h"

namespace shadelab {

enum class AlphaMode { Opaque, Mask, Blend };

// GL enums, stored as glTF stores them (glTF uses GL's values).
struct Sampler {
    int magFilter = 0x2601; // GL_LINEAR
    int minFilter = 0x2703; // GL_LINEAR_MIPMAP_LINEAR (glTF leaves it to the viewer)
    int wrapS = 0x2901;     // GL_REPEAT
    int wrapT = 0x2901;
};

struct Texture {
    int image = -1; // index into Scene::images
    Sampler sampler;
};

// The lecture's material: k_a = k_d = k_s = the surface colour
// baseColorFactor x baseColorTexture x COLOR_0 (see docs/DESIGN.md, "material model").
struct Material {
    std::string name;
    vec4 baseColorFactor{1.0f};
    int baseColorTexture = -1; // index into Scene::textures
    int baseColorTexCoord = 0; // which TEXCOORD_n the texture reads
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
};

// The builder and the counts of a procedural mesh (scene/procedural.h): uvSphere(u = segments,
// v = rings), torus(u = major, v = minor segments), plane(u = v = subdivisions), teapot(u = v =
// tessellation).
struct GridLayout {
    AnalyticSurface::Kind kind = AnalyticSurface::Kind::Sphere;
    int u = 0, v = 0;
};

// A triangle list. Every attribute array is empty or has positions.size() entries.
struct Mesh {
    std::string name;
    std::vector<vec3> positions;
    std::vector<vec3> normals;          // empty when the file has none
    std::vector<vec2> texcoords[2];     // TEXCOORD_0, TEXCOORD_1
    std::vector<vec4> colors;           // COLOR_0, RGB widened with alpha 1
    std::vector<std::uint32_t> indices; // three per triangle, counter-clockwise = front
    int material = -1;                  // index into Scene::materials, -1 = glTF's default material
    // The normals are Phong's interpolated eye-space normals, written back to model space
    // (scene/subdivision.h): Gouraud and Phong use them as they are (not --normals, and not
    // renormalised in the vertex shader: ShaderVariant::normalsAsGiven).
    bool normalsAsInterpolated = false;
    // The surface the triangles approximate, for procedural meshes (the exact renderer's).
    std::optional<AnalyticSurface> surface;
    // How a procedural mesh's vertices lie in rows and columns (scene/grid_chart.h), so that
    // --mode auto can draw the same surface with fewer triangles (scene/coarse_grid.h).
    std::optional<GridLayout> grid;

    std::size_t triangleCount() const { return indices.size() / 3; }
};

// `mesh` with only the vertices `indices` use, in their order: a part of a drawing holds (and
// uploads) its own vertices, not the whole mesh's. The values are copied bit for bit, so where
// two parts meet they still share every position and normal (no crack).
Mesh withOnlyUsedVertices(const Mesh& mesh, const std::vector<std::uint32_t>& indices);

struct Instance {
    int mesh = 0;
    dmat4 worldFromModel{1.0};
};

struct Camera {
    std::string name;
    bool perspective = true;
    double yfovRadians = 0.7853981633974483; // perspective
    double xmag = 1.0, ymag = 1.0;           // orthographic half extents
    double znear = 0.1;
    std::optional<double> zfar; // none: infinite perspective
    dmat4 worldFromCamera{1.0};
};

enum class LightType { Directional, Point, Spot };

// KHR_lights_punctual, placed in world space. Lights point down their local -Z.
struct Light {
    std::string name;
    LightType type = LightType::Point;
    vec3 color{1.0f};
    float intensity = 1.0f;
    double innerConeRadians = 0.0;
    double outerConeRadians = 0.7853981633974483;
    dvec3 positionWorld{0.0};
    dvec3 directionWorld{0.0, 0.0, -1.0}; // where the light shines
};

struct Bounds {
    dvec3 min{0.0}, max{0.0};
    bool empty = true;
    void add(const dvec3& p);
    dvec3 center() const { return (min + max) * 0.5; }
};

// The most lights a scene draws with: each is a uniform of every draw's shaders (3 vectors, 5
// with a spot cone), and GLES 3.0 guarantees 224 fragment uniform vectors. A glTF file that
// places more is drawn with its first kMaxSceneLights, and warned.
inline constexpr std::size_t kMaxSceneLights = 32;

struct Scene {
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Image> images;
    std::vector<Camera> cameras;
    std::vector<Light> lights; // at most kMaxSceneLights

    const Material& materialOf(const Mesh& mesh) const;
    std::size_t triangleCount() const;
};

// The centre of the world-space bounding box and the radius of the sphere around it that
// holds every instanced vertex.
struct BoundingSphere {
    dvec3 center{0.0};
    double radius = 0.0;
};
BoundingSphere boundingSphere(const Scene& scene);

} // namespace shadelab
