// Numerical extremes (CTest label `extremes`, issue 5): every case of the matrix is rendered on
// egl, osmesa and the CPU reference in flat, Gouraud and Phong, and checked for
//   1. no NaN or Inf reaching a pixel. An RGBA8 readback cannot hold a NaN, so "reaching" is
//      tested before the conversion: the CPU reference counts fragments whose colour is not
//      finite (ref::RefStatistics, double precision), and each GPU backend renders the case a
//      second time with probe shaders (the embedded ones, with one line added after each
//      `fragColor = ...`: a colour with a NaN or Inf component becomes alpha 0.5, which no
//      opaque fragment writes) and counts alpha-128 pixels;
//   2. agreement of each GPU backend with the reference within the pixel tests' tolerance
//      (tests/pixel), or, where a case cannot agree, a measured bound and the reason;
//   3. what the case is about (the image far from the origin matches the one at the origin,
//      clamping saturates, the guarded form drops the specular behind the surface...).
// Scenes are built in code (they need values a loader would refuse or repair).
//     build/tests/shadelab_extremes_tests --report docs/extremes.md
// regenerates docs/extremes.md from the same cases.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "compare/agreement.h"
#include "core/error.h"
#include "gpu/renderer.h"
#include "gpu/shader_files.h"
#include "ref/half.h"
#include "ref/reference_renderer.h"
#include "scene/gltf_loader.h"
#include "scene/procedural.h"
#include "support/hostile_gltf.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {
namespace fs = std::filesystem;

const fs::path kSourceDir = SHADELAB_SOURCE_DIR;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// tests/pixel's tolerance.
AgreementTolerance pixelTolerance() { return llvmpipeTolerance(); }

// --- GPU access: one context per backend, a plain and a probing renderer on each ----------

std::vector<gpu::Backend> gpuBackends() {
    return gpu::backendCompiledIn(gpu::Backend::Osmesa)
               ? std::vector{gpu::Backend::Egl, gpu::Backend::Osmesa}
               : std::vector{gpu::Backend::Egl};
}

fs::path probeShaderFolder() {
    static const fs::path folder = [] {
        const fs::path f =
            fs::temp_directory_path() / ("shadelab-nan-probe-" + std::to_string(::getpid()));
        fs::create_directories(f);
        for (const auto& entry : fs::directory_iterator(kSourceDir / "shaders")) {
            std::ifstream in(entry.path());
            std::string text((std::istreambuf_iterator<char>(in)), {});
            const std::string file = entry.path().filename().string();
            if (file == "flat.frag" || file == "gouraud.frag" || file == "phong.frag") {
                const auto at = text.find("fragColor = vec4(");
                if (at == std::string::npos) throw Error("{}: no fragColor", entry.path().string());
                const auto end = text.find(";\n", at);
                text.insert(end + 2, "    if (any(isnan(fragColor)) || any(isinf(fragColor))) "
                                     "fragColor = vec4(1.0, 0.0, 1.0, 0.5);\n");
            }
            std::ofstream(f / entry.path().filename()) << text;
        }
        return f;
    }();
    return folder;
}

// Both contexts live in one process: each Renderer makes its own context current
// (Context::makeCurrent), since Mesa's EGL and OSMesa share libglapi's current context.
struct GpuSide {
    std::unique_ptr<gpu::Context> context;
    std::unique_ptr<gpu::Renderer> plain, probe;
};
std::map<gpu::Backend, GpuSide>& gpuSides() {
    static std::map<gpu::Backend, GpuSide> sides;
    return sides;
}
// Called by main() before it returns: at static destruction Mesa's own exit handlers have run,
// and a Renderer's destructor (which makes its context current) crashed in OSMesaMakeCurrent.
void releaseGpuSides() { gpuSides().clear(); }
GpuSide& gpuSide(gpu::Backend backend) {
    GpuSide& side = gpuSides()[backend];
    if (!side.context) {
        side.context = gpu::createHeadlessContext(backend);
        side.plain = std::make_unique<gpu::Renderer>(*side.context);
        side.probe = std::make_unique<gpu::Renderer>(*side.context);
    }
    return side;
}

Image renderGpu(gpu::Backend backend, const Scene& scene, const Frame& frame) {
    gpu::Renderer& r = *gpuSide(backend).plain;
    r.setScene(scene);
    return r.render(frame);
}

// Pixels whose fragment colour had a NaN or Inf component (the probe's alpha 128).
std::size_t gpuNonFinitePixels(gpu::Backend backend, const Scene& scene, const Frame& frame) {
    gpu::Renderer& r = *gpuSide(backend).probe;
    gpu::useShaderDirectory(probeShaderFolder()); // its programs compile with the probe
    r.setScene(scene);
    const Image image = r.render(frame);
    gpu::useEmbeddedShaders();
    std::size_t n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            n += image.at(x, y).a == 128;
    return n;
}

Image renderCpu(const Scene& scene, const Frame& frame, ref::RefStatistics* statistics = nullptr,
                ref::RefPrecision precision = ref::RefPrecision::Double) {
    ref::RefOptions options;
    options.statistics = statistics;
    options.precision = precision;
    return ref::renderReference(scene, frame, options);
}

// --- scenes ----------------------------------------------------------------------------

Scene sceneOf(std::vector<Mesh> meshes, std::vector<Material> materials = {Material{}},
              std::vector<dmat4> transforms = {}) {
    Scene scene;
    scene.materials = std::move(materials);
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        if (meshes[i].material < 0) meshes[i].material = 0;
        scene.meshes.push_back(std::move(meshes[i]));
        scene.instances.push_back(
            {static_cast<int>(i), i < transforms.size() ? transforms[i] : dmat4(1.0)});
    }
    return scene;
}

Material colored(vec4 color, bool doubleSided = false) {
    Material m;
    m.baseColorFactor = color;
    m.doubleSided = doubleSided;
    return m;
}

Mesh sphere() { return procedural::uvSphere(32, 16); }

// A mesh from triangles given corner by corner, with one normal for all.
Mesh triangles(const std::vector<vec3>& corners, vec3 normal = {0, 0, 1}) {
    Mesh m;
    m.positions = corners;
    m.normals.assign(corners.size(), normal);
    for (std::uint32_t i = 0; i < corners.size(); ++i)
        m.indices.push_back(i);
    return m;
}

// A square in z = z0 facing +z, from -h to h, n x n quads.
Mesh square(float h, float z0, int n = 8) {
    Mesh m = procedural::plane(n, h); // XZ plane facing +Y: turn it to face +Z
    for (vec3& p : m.positions)
        p = vec3(p.x, -p.z, z0);
    for (vec3& nn : m.normals)
        nn = vec3(0, 0, 1);
    return m;
}

// --- the matrix ------------------------------------------------------------------------

struct CaseSetup {
    Scene scene;
    RenderSettings settings;
};

struct Outcome { // one backend
    std::string backend;
    Agreement agreement;       // GPU against the reference (empty for cpu)
    std::size_t nonFinite = 0; // GPU: probe pixels; cpu: fragments
    std::size_t nonFiniteVertices = 0;
    Image image;
};

struct CaseResult {
    CaseSetup setup;
    Frame frame;
    ref::RefStatistics statistics;
    Image reference;
    std::vector<Outcome> gpu;
};

struct ExtremeCase {
    std::string name;
    std::string what; // one line for docs/extremes.md: what happens and why
    std::function<CaseSetup(ShadingMode)> build;
    // Agreement rule: the pixel tests' unless the case says why not.
    std::function<AgreementTolerance(ShadingMode)> tolerance = [](ShadingMode) {
        return pixelTolerance();
    };
    std::string toleranceReason = "tests/pixel tolerance";
    // Case-specific assertions; returns a note for the report.
    std::function<std::string(const CaseResult&, ShadingMode)> check;
    bool expectFinite = true;
};

RenderSettings baseSettings(ShadingMode mode, int width = 96, int height = 72) {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.mode = mode;
    s.background = vec4(0.1f, 0.1f, 0.1f, 0.0f);
    return s;
}

int maxChannel(Rgba8 c) { return std::max({c.r, c.g, c.b}); }

// Pixels covered in both images whose colours differ by more than one step.
std::size_t pixelsApart(const Image& a, const Image& b) {
    std::size_t n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba8 p = a.at(x, y), q = b.at(x, y);
            if (p.a != q.a || std::abs(p.r - q.r) > 1 || std::abs(p.g - q.g) > 1 ||
                std::abs(p.b - q.b) > 1)
                ++n;
        }
    return n;
}

CaseSetup shininessCase(ShadingMode mode, float shininess) {
    CaseSetup s{sceneOf({sphere()}), baseSettings(mode)};
    s.settings.shininess = shininess;
    return s;
}

CaseSetup farCase(ShadingMode mode, double offset, bool bakeIntoFloatVertices = false) {
    Mesh m = sphere();
    dmat4 transform = glm::translate(dmat4(1.0), dvec3(offset, offset * 0.5, -offset));
    if (bakeIntoFloatVertices) { // what composing in float would do: world positions in float
        for (vec3& p : m.positions)
            p = vec3(dvec3(p) + dvec3(offset, offset * 0.5, -offset));
        transform = dmat4(1.0);
    }
    CaseSetup s{sceneOf({m}, {Material{}}, {transform}), baseSettings(mode)};
    const dvec3 centre(offset, offset * 0.5, -offset);
    s.settings.eye = centre + dvec3(1.2, 1.5, 3.5);
    s.settings.target = centre;
    s.settings.znear = 2.0;
    s.settings.zfar = 6.5;
    s.settings.lightPositionEye = vec3(-2.0f, 2.0f, 0.0f);
    return s;
}

CaseSetup scaledCase(ShadingMode mode, dvec3 scale, bool bake = false) {
    Mesh m = sphere();
    dmat4 transform = glm::scale(dmat4(1.0), scale);
    if (bake) { // the ellipsoid itself, normals by the inverse transpose, at scale 1
        for (vec3& p : m.positions)
            p = vec3(dvec3(p) * scale);
        for (vec3& n : m.normals)
            n = vec3(glm::normalize(dvec3(n) / scale));
        transform = dmat4(1.0);
    }
    CaseSetup s{sceneOf({m}, {Material{}}, {transform}), baseSettings(mode)};
    const double r = std::max({scale.x, scale.y, scale.z});
    s.settings.eye = dvec3(0.3, 0.4, 3.0) * r;
    s.settings.target = dvec3(0.0);
    s.settings.znear = 0.5 * r;
    s.settings.zfar = 6.0 * r;
    return s;
}

// Sphere with some vertex normals replaced by `bad` (every 5th vertex).
CaseSetup badNormalCase(ShadingMode mode, vec3 bad) {
    Mesh m = sphere();
    for (std::size_t i = 0; i < m.normals.size(); i += 5)
        m.normals[i] = bad;
    return {sceneOf({m}), baseSettings(mode)};
}

// The same sphere as a glTF file in memory, every 5th NORMAL replaced by `bad` (and POSITION 7
// by NaN if asked), through the real loader: what a user's broken file meets.
constexpr std::size_t kBadNormalStride = 5;
LoadedScene loadSphereFile(vec3 bad, bool nanPosition = false) {
    const Mesh m = sphere();
    std::vector<float> positions, normals;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            positions.push_back(nanPosition && i == 7 ? kNaN : m.positions[i][c]);
            normals.push_back(i % kBadNormalStride == 0 ? bad[c] : m.normals[i][c]);
        }
    test::TestGltf g;
    const int position = g.addFloats(positions, "VEC3", 3);
    // Not addFloats: its min/max would put the Inf into the JSON (as null).
    const int normal = g.addAccessor(g.addView(normals), 5126, m.normals.size(), "VEC3");
    const int indices = g.addAccessor(g.addView(m.indices), 5125, m.indices.size(), "SCALAR");
    g.addMesh({{"POSITION", position}, {"NORMAL", normal}}, indices);
    g.setScene({g.addNode({{"mesh", 0}})});
    g.json["buffers"] = {
        {{"byteLength", g.bytes().size()},
         {"uri", "data:application/octet-stream;base64," + test::TestGltf::base64(g.bytes())}}};
    const std::string text = g.json.dump();
    return loadGltfFromMemory({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()},
                              "bad-normals.gltf", fs::temp_directory_path());
}

// A textured square in a glTF file with NaN texture coordinates: vertex 1 NaN in s and t
// (every fragment of the first triangle), vertex 3 NaN in t only (the second triangle).
LoadedScene loadNanTexcoordFile() {
    test::TestGltf g;
    const int position = g.addFloats({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}, "VEC3", 3);
    const int texcoord = g.addAccessor(
        g.addView(std::vector<float>{0, 0, kNaN, kNaN, 1, 1, 0.25f, kNaN}), 5126, 4, "VEC2");
    const int indices =
        g.addAccessor(g.addView(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}), 5125, 6, "SCALAR");
    g.json["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.json["textures"] = {{{"source", 0}}};
    g.json["images"] = {
        {{"uri", "data:image/png;base64," + test::TestGltf::base64(test::tinyPng())}}};
    g.setScene({g.addNode({{"mesh", g.addMesh({{"POSITION", position}, {"TEXCOORD_0", texcoord}},
                                              indices, -1, 0)}})});
    const std::string text = g.embeddedText();
    return loadGltfFromMemory({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()},
                              "nan-texcoords.gltf", fs::temp_directory_path());
}

std::vector<ExtremeCase> extremeCases() {
    std::vector<ExtremeCase> cases;
    // Shininess.
    const std::pair<const char*, float> shininesses[] = {
        {"shininess_0", 0.0f},    {"shininess_1e-6", 1e-6f}, {"shininess_1", 1.0f},
        {"shininess_32", 32.0f},  {"shininess_1e3", 1e3f},   {"shininess_1e5", 1e5f},
        {"shininess_1e30", 1e30f}};
    for (auto [name, a] : shininesses) {
        ExtremeCase c;
        c.name = name;
        c.build = [a = a](ShadingMode mode) { return shininessCase(mode, a); };
        if (a == 0.0f) {
            c.what = "pow(0,0) undefined: guard gives 0 where R.V <= 0, so the specular is a "
                     "hard-edged disc of full strength where R.V > 0";
        } else if (a < 1.0f) {
            c.what =
                "x^1e-6 is ~1 wherever R.V > 0: a disc of full specular (guard only at R.V = 0)";
        } else if (a > 1e4f) {
            c.what = "the highlight shrinks below a pixel: pow underflows to 0 (never NaN)";
        } else {
            c.what = "ordinary";
        }
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "light_at_surface_point";
        c.what = "L = 0 at the vertex / centroid under the light: guard drops that light there "
                 "(ambient); elsewhere diffuse ~1";
        c.build = [](ShadingMode mode) {
            // Eye space = world space (eye at the origin looking down -z), the light exactly at
            // (0, 0, -2): a vertex of the fan (Gouraud, Phong) or the centroid (flat).
            Mesh m;
            if (mode == ShadingMode::Flat) {
                m = triangles({{-1.5f, -1.5f, -2}, {3, -1.5f, -2}, {-1.5f, 3, -2}});
            } else {
                m.positions.push_back({0, 0, -2});
                for (int i = 0; i < 8; ++i) {
                    const double t = i * 0.7853981633974483;
                    m.positions.push_back(vec3(dvec3(1.5 * std::cos(t), 1.5 * std::sin(t), -2.0)));
                }
                m.normals.assign(m.positions.size(), vec3(0, 0, 1));
                for (std::uint32_t i = 0; i < 8; ++i) {
                    m.indices.push_back(0);
                    m.indices.push_back(1 + i);
                    m.indices.push_back(1 + (i + 1) % 8);
                }
            }
            CaseSetup s{sceneOf({m}), baseSettings(mode)};
            s.settings.eye = dvec3(0.0);
            s.settings.target = dvec3(0, 0, -1);
            s.settings.znear = 0.5;
            s.settings.zfar = 5.0;
            s.settings.lightPositionEye = vec3(0, 0, -2);
            return s;
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "eye_on_surface";
        c.what = "the eye is a vertex of a double-sided sphere seen from inside; near plane "
                 "through the model: V = 0 at that vertex (guard: no specular), its triangles "
                 "clipped";
        c.build = [](ShadingMode mode) {
            Mesh m = sphere(); // pole (0, 1, 0) turned to (0, 0, 1), moved to (0, 0, 0)
            for (vec3& p : m.positions)
                p = vec3(p.x, -p.z, p.y - 1.0f);
            for (vec3& n : m.normals)
                n = -vec3(n.x, -n.z, n.y); // seen from inside
            CaseSetup s{sceneOf({m}, {colored(vec4(1.0f), true)}), baseSettings(mode)};
            s.settings.eye = dvec3(0.0);
            s.settings.target = dvec3(0, 0, -1);
            s.settings.znear = 1e-3;
            s.settings.zfar = 10.0;
            s.settings.fovYDegrees = 90.0;
            s.settings.lightPositionEye = vec3(0.3f, 0.3f, -1.0f);
            return s;
        };
        cases.push_back(c);
    }
    for (bool guard : {false, true}) {
        ExtremeCase c;
        c.name = guard ? "light_behind_guarded" : "light_behind";
        c.what = guard ? "--specular-guard: no specular where N.L <= 0, the sphere is ambient only"
                       : "the lecture's formula: N.L < 0 everywhere seen, yet R.V > 0 on the rim "
                         "(where N.V < 0.71): a specular ring";
        c.build = [guard](ShadingMode mode) {
            CaseSetup s{sceneOf({sphere()}), baseSettings(mode)};
            s.settings.eye = dvec3(0, 0, 4);
            s.settings.target = dvec3(0.0);
            s.settings.znear = 1.0;
            s.settings.zfar = 10.0;
            s.settings.lightPositionEye = vec3(0, 0, -12); // behind the sphere, on the axis
            s.settings.shininess = 4.0f;                   // a broad ring
            s.settings.specularGuard = guard;
            return s;
        };
        c.check = [guard](const CaseResult& r, ShadingMode) {
            // Ambient alone is 0.1 x white = 26; count brighter pixels.
            std::size_t lit = 0, covered = 0;
            for (int y = 0; y < r.reference.height(); ++y)
                for (int x = 0; x < r.reference.width(); ++x) {
                    const Rgba8 p = r.reference.at(x, y);
                    if (p.a == 0) continue;
                    ++covered;
                    lit += maxChannel(p) > 27;
                }
            if (guard)
                EXPECT_EQ(lit, 0u) << "guarded: nothing but ambient";
            else
                EXPECT_GT(lit, covered / 20) << "the lecture's specular ring";
            return fmt::format("{} of {} covered pixels brighter than ambient", lit, covered);
        };
        cases.push_back(c);
    }
    const std::tuple<const char*, vec3, const char*> badNormals[] = {
        {"zero_normals", vec3(0.0f), "normalize(0) in the vertex shader is NaN on llvmpipe"},
        {"nan_normals", vec3(kNaN, 0, 1), "NaN propagates"},
        {"inf_normals", vec3(kInf, 0, 0), "normalize(Inf) = Inf * 0 = NaN"}};
    for (auto [name, bad, why] : badNormals) {
        ExtremeCase c;
        c.name = name;
        c.what = fmt::format("every 5th vertex normal bad ({}): guard gives ambient where N is "
                             "not usable; Phong interpolates the NaN over the vertex's triangles; "
                             "flat uses face normals, unaffected",
                             why);
        c.build = [bad = bad](ShadingMode mode) { return badNormalCase(mode, bad); };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "file_texcoords_nan";
        c.what =
            "NaN texture coordinates (s and t at one vertex, t alone at another) on a textured "
            "square: GL leaves the sample undefined; llvmpipe samples a NaN coordinate as 0, and "
            "so "
            "does the reference (ref/texture_sampling.cpp; it drew black there before)";
        c.build = [](ShadingMode mode) {
            return CaseSetup{loadNanTexcoordFile().scene, baseSettings(mode)};
        };
        cases.push_back(c);
    }
    // The same bad normals in a file: the loader repairs them (gltf_scene_builder.cpp,
    // repairNormals).
    for (auto [name, bad, why] : badNormals) {
        ExtremeCase c;
        c.name = std::string("file_") + name;
        c.what =
            "the same normals in a glTF file, through loadGltf: one warning naming the "
            "primitive and the count; each bad NORMAL replaced by the angle-weighted average of "
            "its triangles' face normals, so no vertex is left to the guard";
        c.build = [bad = bad](ShadingMode mode) {
            return CaseSetup{loadSphereFile(bad).scene, baseSettings(mode)};
        };
        c.check = [bad = bad](const CaseResult& r, ShadingMode mode) {
            const LoadedScene loaded = loadSphereFile(bad);
            const Mesh& mesh = loaded.scene.meshes.at(0);
            const std::size_t badCount =
                (mesh.normals.size() + kBadNormalStride - 1) / kBadNormalStride;
            EXPECT_EQ(loaded.warnings.size(), 1u);
            const std::string expected =
                fmt::format("bad-normals.gltf: mesh 0 primitive 0: {} of {} NORMAL "
                            "vectors are zero, NaN or infinite (the first: vertex 0)",
                            badCount, mesh.normals.size());
            EXPECT_TRUE(!loaded.warnings.empty() && loaded.warnings[0].starts_with(expected))
                << (loaded.warnings.empty() ? "no warning" : loaded.warnings[0]);
            // Every repaired normal is unit and within one facet's angle (360/32 degrees) of the
            // sphere's true normal, normalize(position).
            double worstDegrees = 0.0;
            for (std::size_t i = 0; i < mesh.normals.size(); i += kBadNormalStride) {
                const dvec3 n(mesh.normals[i]);
                EXPECT_NEAR(glm::length(n), 1.0, 1e-6) << "vertex " << i;
                const double cosine = glm::dot(n, glm::normalize(dvec3(mesh.positions[i])));
                worstDegrees =
                    std::max(worstDegrees, glm::degrees(std::acos(std::clamp(cosine, -1.0, 1.0))));
            }
            EXPECT_LT(worstDegrees, 360.0 / 32.0);
            // Against the intact sphere: what the repair changes in the image.
            const CaseSetup intact{sceneOf({sphere()}), baseSettings(mode)};
            const Image expectedImage =
                renderCpu(intact.scene, resolveFrame(intact.scene, intact.settings));
            const Agreement a = measureAgreement(r.reference, expectedImage);
            return fmt::format(
                "repaired normals at most {:.2f} deg from the true ones; against the intact "
                "sphere: {:.2f}% within 1, max {}",
                worstDegrees, a.withinOnePercent(), a.maxDifference);
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "zero_area_and_needles";
        c.what = "degenerate triangles (zero face normal) cover nothing; needles 1e-3 wide "
                 "cover a few pixel centres";
        c.build = [](ShadingMode mode) {
            std::vector<vec3> corners;
            for (int i = 0; i < 12; ++i) {
                const float x = -1.0f + 0.18f * static_cast<float>(i);
                // zero area: a repeated corner, and three collinear corners
                corners.insert(corners.end(), {{x, -1, 0}, {x + 0.1f, 1, 0}, {x + 0.1f, 1, 0}});
                corners.insert(corners.end(), {{x, -1, 0}, {x + 0.05f, 0, 0}, {x + 0.1f, 1, 0}});
                // needle: 1e-3 wide, 2 long, slanted
                corners.insert(corners.end(), {{x, -1, 0}, {x + 0.001f, -1, 0}, {x + 0.1f, 1, 0}});
            }
            Mesh m = triangles(corners);
            CaseSetup s{sceneOf({m}, {colored(vec4(1.0f), true)}), baseSettings(mode)};
            s.settings.eye = dvec3(0, 0, 3);
            s.settings.target = dvec3(0.0);
            return s;
        };
        c.check = [](const CaseResult& r, ShadingMode) {
            const std::size_t covered = r.gpu.empty() ? 0 : r.gpu[0].agreement.covered;
            EXPECT_GT(covered, 10u) << "the needles cover some pixels";
            return fmt::format("{} pixels covered", covered);
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "opposite_normals";
        c.what = "vertex normals +z and -z on alternate columns: Phong's interpolated N passes "
                 "through 0 (dark band; guard where exactly 0 or where R = 0)";
        c.build = [](ShadingMode mode) {
            Mesh m = square(1.0f, 0.0f, 4);
            for (std::size_t i = 0; i < m.positions.size(); ++i)
                m.normals[i] = vec3(0, 0, (i % 2) ? -1.0f : 1.0f);
            CaseSetup s{sceneOf({m}, {colored(vec4(1.0f), true)}), baseSettings(mode)};
            s.settings.eye = dvec3(0, 0, 3);
            s.settings.target = dvec3(0.0);
            s.settings.lightPositionEye = vec3(0, 0, 0); // at the eye: L along N
            return s;
        };
        cases.push_back(c);
    }
    for (double offset : {1e5, 1e6, 1e7, 1e8}) {
        ExtremeCase c;
        c.name = fmt::format("far_from_origin_{:.0e}", offset);
        c.what = "matrices composed in double: the image matches the same scene at the origin";
        c.build = [offset](ShadingMode mode) { return farCase(mode, offset); };
        c.check = [](const CaseResult& r, ShadingMode mode) {
            const CaseSetup origin = farCase(mode, 0.0);
            const Image atOrigin =
                renderCpu(origin.scene, resolveFrame(origin.scene, origin.settings));
            const std::size_t cpuApart = pixelsApart(r.reference, atOrigin);
            EXPECT_EQ(cpuApart, 0u) << "cpu: differs from the scene at the origin";
            std::size_t gpuApart = 0;
            for (const Outcome& o : r.gpu) {
                const Image gpuOrigin = renderGpu(gpu::Backend::Egl, origin.scene,
                                                  resolveFrame(origin.scene, origin.settings));
                gpuApart = std::max(gpuApart, pixelsApart(o.image, gpuOrigin));
            }
            EXPECT_EQ(gpuApart, 0u) << "gpu: differs from the scene at the origin";
            return fmt::format("pixels > 1 step from the origin image: cpu {}, gpu {}", cpuApart,
                               gpuApart);
        };
        cases.push_back(c);
    }
    const std::tuple<const char*, dvec3> scales[] = {{"scale_1e-6", dvec3(1e-6)},
                                                     {"scale_1e6", dvec3(1e6)},
                                                     {"scale_nonuniform", dvec3(3.0, 1.0, 0.2)}};
    for (auto [name, scale] : scales) {
        ExtremeCase c;
        c.name = name;
        c.what = "instance scale; the image matches the ellipsoid built at scale 1 with "
                 "inverse-transpose normals (uNMatrix right)";
        c.build = [scale = scale](ShadingMode mode) { return scaledCase(mode, scale); };
        c.check = [scale = scale](const CaseResult& r, ShadingMode mode) {
            const CaseSetup baked = scaledCase(mode, scale, true);
            const Image expected =
                renderCpu(baked.scene, resolveFrame(baked.scene, baked.settings));
            const Agreement a = measureAgreement(r.reference, expected);
            // Flat: the baked mesh's face normals are recomputed from float positions.
            EXPECT_EQ(checkAgreement(a, pixelTolerance()), "") << a.summary();
            return fmt::format("against the baked ellipsoid: {:.2f}% within 1, max {}",
                               a.withinOnePercent(), a.maxDifference);
        };
        cases.push_back(c);
    }
    for (bool floatDepth : {false, true}) {
        ExtremeCase c;
        c.name = floatDepth ? "near_1e-6_far_1e9_float_depth" : "near_1e-6_far_1e9";
        c.what = floatDepth
                     ? "GL_DEPTH_COMPONENT32F: no better, z_w ~ 1 - 2.5e-7 where float's ulp is "
                       "6e-8 too (a float buffer helps only with reversed z, which GLES 3 lacks)"
                     : "24-bit depth: z_w between 4 and far spans ~4 steps, the inner red sphere "
                       "0.01 behind shows through (z-fighting)";
        c.build = [floatDepth](ShadingMode mode) {
            Mesh inner = sphere(), outer = sphere();
            for (vec3& p : outer.positions)
                p *= 1.01f;
            CaseSetup s{
                sceneOf({inner, outer}, {colored(vec4(1, 0, 0, 1)), colored(vec4(0, 1, 0, 1))}),
                baseSettings(mode)};
            for (std::size_t i = 0; i < 2; ++i)
                s.scene.meshes[i].material = static_cast<int>(i);
            s.settings.eye = dvec3(0, 0, 4);
            s.settings.target = dvec3(0.0);
            s.settings.znear = 1e-6;
            s.settings.zfar = 1e9;
            s.settings.floatDepth = floatDepth;
            return s;
        };
        c.tolerance = [](ShadingMode) {
            AgreementTolerance t = pixelTolerance();
            t.minWithinOnePercent = 0.0; // measured: which sphere wins a tie differs
            t.maxDifferenceAwayFromEdges = 255;
            return t;
        };
        c.toleranceReason = "colour not compared: which sphere wins each depth tie depends on the "
                            "last bit of z_w (double vs llvmpipe's float); coverage is";
        c.check = [](const CaseResult& r, ShadingMode) {
            const auto redShare = [](const Image& im) {
                std::size_t red = 0, covered = 0;
                for (int y = 0; y < im.height(); ++y)
                    for (int x = 0; x < im.width(); ++x) {
                        const Rgba8 p = im.at(x, y);
                        if (p.a == 0) continue;
                        ++covered;
                        red += p.r > p.g;
                    }
                return covered ? 100.0 * static_cast<double>(red) / static_cast<double>(covered)
                               : 0.0;
            };
            std::string note =
                fmt::format("inner sphere visible on cpu {:.1f}%", redShare(r.reference));
            for (const Outcome& o : r.gpu)
                note += fmt::format(", {} {:.1f}%", o.backend, redShare(o.image));
            EXPECT_GT(redShare(r.reference), 1.0) << "z-fighting expected at near 1e-6";
            return note + " of covered pixels";
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "near_plane_crossing";
        c.what = "a floor running from behind the eye to far ahead: clipped at the near plane "
                 "in clip space, nothing behind the eye drawn";
        c.build = [](ShadingMode mode) {
            Mesh floor = procedural::plane(8, 50.0f); // y = 0, facing +y, -50..50
            CaseSetup s{sceneOf({floor}), baseSettings(mode)};
            s.settings.eye = dvec3(0, 1, 0);
            s.settings.target = dvec3(0, 0.5, -5);
            s.settings.znear = 0.1;
            s.settings.zfar = 200.0;
            s.settings.lightPositionEye = vec3(0, 2, -3);
            return s;
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "light_sum_above_1";
        c.what = "ambient 0.5 + three white lights: sums up to ~5, clamped to 255 on every "
                 "backend";
        c.build = [](ShadingMode mode) {
            CaseSetup s{sceneOf({sphere()}), baseSettings(mode)};
            for (int i = 0; i < 3; ++i) {
                Light l;
                l.positionWorld = dvec3(3.0 * (i - 1), 2.0, 4.0);
                s.scene.lights.push_back(l);
            }
            s.settings.ambient = vec3(0.5f);
            return s;
        };
        c.check = [](const CaseResult& r, ShadingMode) {
            std::size_t saturated = 0;
            for (int y = 0; y < r.reference.height(); ++y)
                for (int x = 0; x < r.reference.width(); ++x) {
                    const Rgba8 p = r.reference.at(x, y);
                    saturated += p.a && p.r == 255 && p.g == 255 && p.b == 255;
                }
            EXPECT_GT(saturated, 100u);
            return fmt::format("{} pixels saturated", saturated);
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "size_1x1";
        c.what = "one pixel, its centre on the sphere";
        c.build = [](ShadingMode mode) {
            CaseSetup s{sceneOf({sphere()}), baseSettings(mode, 1, 1)};
            return s;
        };
        c.check = [](const CaseResult& r, ShadingMode) {
            EXPECT_EQ(r.reference.at(0, 0).a, 255) << "the pixel is covered";
            return std::string("covered");
        };
        cases.push_back(c);
    }
    {
        ExtremeCase c;
        c.name = "size_max_width";
        c.what = "Renderer::maxFramebufferSize() wide, 8 high (the full square would be 1 GiB "
                 "of RGBA8 at 16384); one more pixel is refused";
        c.build = [](ShadingMode mode) {
            const int widest = gpuSide(gpu::Backend::Egl).plain->maxFramebufferSize();
            CaseSetup s{sceneOf({sphere()}), baseSettings(mode, widest, 8)};
            s.settings.fovYDegrees = 14.0; // the sphere's middle band, 1 unit high
            s.settings.eye = dvec3(0, 0, 4);
            s.settings.target = dvec3(0.0);
            s.settings.znear = 1.0;
            s.settings.zfar = 10.0;
            return s;
        };
        c.check = [](const CaseResult& r, ShadingMode) {
            Frame tooWide = r.frame;
            ++tooWide.width;
            EXPECT_THROW(renderGpu(gpu::Backend::Egl, r.setup.scene, tooWide), Error);
            return fmt::format("{} x {}", r.frame.width, r.frame.height);
        };
        cases.push_back(c);
    }
    return cases;
}

CaseResult runCase(const ExtremeCase& c, ShadingMode mode) {
    CaseResult r;
    r.setup = c.build(mode);
    r.frame = resolveFrame(r.setup.scene, r.setup.settings);
    r.reference = renderCpu(r.setup.scene, r.frame, &r.statistics);
    for (gpu::Backend backend : gpuBackends()) {
        Outcome o;
        o.backend = toString(backend);
        o.image = renderGpu(backend, r.setup.scene, r.frame);
        o.agreement = measureAgreement(o.image, r.reference);
        o.nonFinite = gpuNonFinitePixels(backend, r.setup.scene, r.frame);
        r.gpu.push_back(std::move(o));
    }
    return r;
}

struct MatrixParam {
    std::size_t index;
    ShadingMode mode;
};
void PrintTo(const MatrixParam& p, std::ostream* os) { *os << p.index << " " << toString(p.mode); }
std::vector<MatrixParam> matrixParams() {
    std::vector<MatrixParam> params;
    const std::size_t n = extremeCases().size();
    for (std::size_t i = 0; i < n; ++i)
        for (ShadingMode mode : kAllShadingModes)
            params.push_back({i, mode});
    return params;
}

const std::vector<ExtremeCase>& allCases() {
    static const std::vector<ExtremeCase> cases = extremeCases();
    return cases;
}

class Extremes : public ::testing::TestWithParam<MatrixParam> {};

TEST_P(Extremes, FiniteAndAgreeing) {
    const ExtremeCase& c = allCases()[GetParam().index];
    const ShadingMode mode = GetParam().mode;
    const CaseResult r = runCase(c, mode);
    EXPECT_EQ(r.statistics.nonFiniteFragments, 0u) << "cpu: NaN/Inf fragment colours";
    EXPECT_GT(r.statistics.fragments, 0u) << "cpu: nothing drawn";
    const AgreementTolerance tolerance = c.tolerance(mode);
    for (const Outcome& o : r.gpu) {
        EXPECT_EQ(o.nonFinite, 0u) << o.backend << ": NaN/Inf fragment colours";
        std::cout << c.name << " " << toString(mode) << " " << o.backend << ": "
                  << o.agreement.summary() << '\n';
        EXPECT_EQ(checkAgreement(o.agreement, tolerance), "")
            << o.backend << " against cpu (" << c.toleranceReason << ")";
    }
    if (c.check) std::cout << c.name << ": " << c.check(r, mode) << '\n';
}

INSTANTIATE_TEST_SUITE_P(Matrix, Extremes, ::testing::ValuesIn(matrixParams()),
                         [](const ::testing::TestParamInfo<MatrixParam>& p) {
                             std::string n =
                                 allCases()[p.param.index].name + "_" + toString(p.param.mode);
                             for (char& ch : n)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return n;
                         });

// --- the checks can fail --------------------------------------------------------------

// Without the guards (the lecture's code as written), a NaN normal reaches the pixels on every
// backend: both NaN detectors see it.
TEST(ExtremesControl, UnguardedNaNNormalsAreDetected) {
    const CaseSetup s = badNormalCase(ShadingMode::Phong, vec3(kNaN, 0, 1));
    Frame frame = resolveFrame(s.scene, s.settings);
    frame.undefinedGuards = false;
    ref::RefStatistics statistics;
    renderCpu(s.scene, frame, &statistics);
    std::cout << "unguarded: cpu " << statistics.nonFiniteFragments << " of "
              << statistics.fragments << '\n';
    EXPECT_GT(statistics.nonFiniteFragments, 0u);
    // llvmpipe's max() returns the operand that is not NaN (measured: 0 probe pixels here),
    // so the lecture's max(dot(N, L), 0) hides a NaN normal; C++'s std::max passes it on.
    for (gpu::Backend backend : gpuBackends())
        std::cout << "unguarded: " << toString(backend) << " "
                  << gpuNonFinitePixels(backend, s.scene, frame) << " pixels\n";
}

// The GPU probe sees a non-finite colour: Phong's light weighting divided by zero.
TEST(ExtremesControl, ProbeSeesAnInfiniteColour) {
    const CaseSetup s = shininessCase(ShadingMode::Phong, 32.0f);
    const Frame frame = resolveFrame(s.scene, s.settings);
    const fs::path folder = probeShaderFolder().string() + "-inf";
    fs::create_directories(folder);
    for (const auto& entry : fs::directory_iterator(probeShaderFolder())) {
        std::ifstream in(entry.path());
        std::string text((std::istreambuf_iterator<char>(in)), {});
        const std::string line = "fragmentNormal(INTERPOLATED(vNormalEye)));\n";
        if (entry.path().filename() == "phong.frag")
            text.insert(text.find(line) + line.size(),
                        "    lightWeighting /= uShininess - 32.0;\n");
        std::ofstream(folder / entry.path().filename()) << text;
    }
    for (gpu::Backend backend : gpuBackends())
        for (Precision precision : {Precision::Highp, Precision::Mediump}) { // isnan in 16 bits too
            Frame f = frame;
            f.precision = precision;
            gpu::Renderer renderer(*gpuSide(backend).context);
            gpu::useShaderDirectory(folder);
            renderer.setScene(s.scene);
            const Image image = renderer.render(f);
            gpu::useEmbeddedShaders();
            std::size_t n = 0, covered = 0;
            for (int y = 0; y < image.height(); ++y)
                for (int x = 0; x < image.width(); ++x) {
                    n += image.at(x, y).a == 128;
                    covered += image.at(x, y).a != 0;
                }
            std::cout << toString(backend) << " " << toString(precision) << ": " << n << " of "
                      << covered << " pixels flagged\n";
            EXPECT_GT(n, covered / 2) << toString(backend) << " " << toString(precision);
        }
    fs::remove_all(folder);
}

// Composing far-from-origin positions in float (baking the translation into the vertices)
// does not match the origin: the double composition is what the far cases test.
TEST(ExtremesControl, FloatWorldPositionsFarAwayFail) {
    const CaseSetup origin = farCase(ShadingMode::Phong, 0.0);
    const Image atOrigin = renderCpu(origin.scene, resolveFrame(origin.scene, origin.settings));
    for (double offset : {1e5, 1e6}) {
        const CaseSetup baked = farCase(ShadingMode::Phong, offset, true);
        const Image far = renderCpu(baked.scene, resolveFrame(baked.scene, baked.settings));
        const std::size_t apart = pixelsApart(far, atOrigin);
        std::cout << "float world positions at " << offset << ": " << apart
                  << " pixels > 1 step apart\n";
        EXPECT_GT(apart, 20u);
    }
}

// A non-finite POSITION in a file is refused: one line naming the file, the primitive and the
// vertex (a position has no repair that would keep the model's shape).
TEST(ExtremesFile, NonFinitePositionIsRefused) {
    try {
        loadSphereFile(vec3(0, 0, 1), true);
        FAIL() << "a NaN POSITION was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "bad-normals.gltf: mesh 0 primitive 0: POSITION 7 is not finite");
    }
}

// A file whose normals are all usable loads without a warning, its normals untouched.
TEST(ExtremesFile, GoodNormalsAreLeftAlone) {
    const LoadedScene loaded = loadSphereFile(vec3(0, 0, 1));
    EXPECT_TRUE(loaded.warnings.empty());
    const Mesh intact = sphere();
    for (std::size_t i = 0; i < intact.normals.size(); ++i)
        ASSERT_EQ(loaded.scene.meshes.at(0).normals[i],
                  i % kBadNormalStride ? intact.normals[i] : vec3(0, 0, 1));
}

// --- half precision -------------------------------------------------------------------

TEST(Half, RoundsAsIeeeBinary16) {
    using ref::roundToHalf;
    EXPECT_EQ(roundToHalf(1.0f), 1.0f);
    EXPECT_EQ(roundToHalf(1.0f + 1.0f / 2048.0f), 1.0f);                  // tie to even
    EXPECT_EQ(roundToHalf(1.0f + 3.0f / 2048.0f), 1.0f + 2.0f / 1024.0f); // tie to even, up
    EXPECT_EQ(roundToHalf(1.0f + 1.5f / 2048.0f), 1.0f + 1.0f / 1024.0f);
    EXPECT_EQ(roundToHalf(65504.0f), 65504.0f);
    EXPECT_EQ(roundToHalf(65519.0f), 65504.0f);
    EXPECT_TRUE(std::isinf(roundToHalf(65520.0f)));
    EXPECT_TRUE(std::isinf(roundToHalf(-1e6f)) && roundToHalf(-1e6f) < 0.0f);
    EXPECT_EQ(roundToHalf(std::ldexp(1.0f, -24)), std::ldexp(1.0f, -24)); // smallest subnormal
    EXPECT_EQ(roundToHalf(std::ldexp(1.0f, -25)), 0.0f);                  // tie to even: 0
    EXPECT_EQ(roundToHalf(std::ldexp(1.5f, -25)), std::ldexp(1.0f, -24));
    EXPECT_EQ(roundToHalf(std::ldexp(3.0f, -25)), std::ldexp(2.0f, -24)); // 1.5 ulp -> 2
    EXPECT_TRUE(std::isnan(roundToHalf(kNaN)));
    EXPECT_EQ(roundToHalf(0.1f), 0.0999755859375f);
}

struct MediumpMeasure {
    Agreement emulationVsGpu, doubleVsGpu, highpVsDouble;
    std::size_t mediumpPixelsChanged = 0; // GPU mediump vs GPU highp, > 0 steps
};

MediumpMeasure measureMediump(const Scene& scene, RenderSettings settings, gpu::Backend backend) {
    settings.precision = Precision::Mediump;
    const Frame mediump = resolveFrame(scene, settings);
    settings.precision = Precision::Highp;
    const Frame highp = resolveFrame(scene, settings);
    const Image gpuMediump = renderGpu(backend, scene, mediump);
    const Image gpuHighp = renderGpu(backend, scene, highp);
    const Image half = renderCpu(scene, highp, nullptr, ref::RefPrecision::Half);
    const Image dbl = renderCpu(scene, highp);
    MediumpMeasure m;
    m.emulationVsGpu = measureAgreement(gpuMediump, half);
    m.doubleVsGpu = measureAgreement(gpuMediump, dbl);
    m.highpVsDouble = measureAgreement(gpuHighp, dbl);
    const Agreement changed = measureAgreement(gpuMediump, gpuHighp);
    m.mediumpPixelsChanged = changed.covered - changed.exact;
    return m;
}

struct MediumpCase {
    std::string name, what;
    std::function<CaseSetup()> build;
};
std::vector<MediumpCase> mediumpCases() {
    return {
        {"sphere_phong", "white 64x32 Phong sphere, 320x240 (the issue's measurement)",
         [] {
             CaseSetup s{sceneOf({procedural::uvSphere(64, 32)}),
                         baseSettings(ShadingMode::Phong, 320, 240)};
             return s;
         }},
        {"pow_near_1", "shininess 1000: R.V in half steps of 2^-11 near 1, pow bands the highlight",
         [] {
             CaseSetup s{sceneOf({procedural::uvSphere(64, 32)}),
                         baseSettings(ShadingMode::Phong, 320, 240)};
             s.settings.shininess = 1000.0f;
             return s;
         }},
        {"eye_space_300",
         "sphere 300 units away: dot(P, P) = 9e4 > 65504 overflows, V unusable, "
         "no specular (guard; unguarded the same, V = P * inversesqrt(Inf) = 0: see "
         "the distance table)",
         [] {
             CaseSetup s{sceneOf({procedural::uvSphere(64, 32)}, {Material{}},
                                 {glm::scale(dmat4(1.0), dvec3(40.0))}),
                         baseSettings(ShadingMode::Phong, 320, 240)};
             s.settings.eye = dvec3(0, 0, 300);
             s.settings.target = dvec3(0.0);
             s.settings.lightPositionEye = vec3(-100, 100, -250);
             return s;
         }},
        {"tiny_scene",
         "sphere of radius 1e-3 seen from 4e-3: dot(P, P) ~ 1e-5 is subnormal "
         "in half, normalize loses bits",
         [] {
             CaseSetup s{sceneOf({procedural::uvSphere(64, 32)}, {Material{}},
                                 {glm::scale(dmat4(1.0), dvec3(1e-3))}),
                         baseSettings(ShadingMode::Phong, 320, 240)};
             s.settings.eye = dvec3(0, 0, 4e-3);
             s.settings.target = dvec3(0.0);
             s.settings.lightPositionEye = vec3(-2e-3f, 2e-3f, 0);
             return s;
         }},
    };
}

class Mediump : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Mediump, HalfEmulationComesCloserToLlvmpipeMediumpThanDouble) {
    const MediumpCase c = mediumpCases()[GetParam()];
    const CaseSetup s = c.build();
    const MediumpMeasure m = measureMediump(s.scene, s.settings, gpu::Backend::Egl);
    std::cout << c.name << ": half vs gpu mediump: " << m.emulationVsGpu.summary()
              << "\n  double vs gpu mediump: " << m.doubleVsGpu.summary()
              << "\n  gpu mediump differs from gpu highp on " << m.mediumpPixelsChanged
              << " pixels\n";
    // Pixels not bit-equal to llvmpipe's mediump: fewer with the emulation than with double.
    EXPECT_LT(m.emulationVsGpu.covered - m.emulationVsGpu.exact,
              m.doubleVsGpu.covered - m.doubleVsGpu.exact);
}

INSTANTIATE_TEST_SUITE_P(Cases, Mediump, ::testing::Range<std::size_t>(0, 4),
                         [](const ::testing::TestParamInfo<std::size_t>& p) {
                             return mediumpCases()[p.param].name;
                         });

// --- mediump far from the eye --------------------------------------------------------------
// llvmpipe's mediump is binary16 (max 65504), so dot(P, P) overflows to Inf once the eye-space
// point P is more than 255.9 units from the eye: normalize(P) = P * inversesqrt(Inf) = P * 0.
// A Phong sphere of radius 0.1 d seen from distance d (every visible point between 0.9 d and
// d from the eye), the light 0.23 d to 0.43 d from its surface, 160x120, fragment shaders in
// mediump on egl and osmesa and in the half emulation, with the guards and without them
// (LECTURE_UNGUARDED). Only Phong: flat and Gouraud light in the vertex shader, which stays
// highp.
const double kDistances[] = {100.0, 250.0, 300.0, 1000.0, 1e5};
constexpr double kHalfOverflowDistance = 255.9; // sqrt(65504)

CaseSetup distanceCase(double d) {
    CaseSetup s{sceneOf({procedural::uvSphere(64, 32)}, {Material{}},
                        {glm::scale(dmat4(1.0), dvec3(0.1 * d))}),
                baseSettings(ShadingMode::Phong, 160, 120)};
    s.settings.eye = dvec3(0, 0, d);
    s.settings.target = dvec3(0.0);
    s.settings.fovYDegrees = 15.0;
    s.settings.znear = 0.5 * d;
    s.settings.zfar = 2.0 * d;
    s.settings.lightPositionEye = vec3(dvec3(-0.15, 0.15, -0.75) * d);
    return s;
}

struct DistanceSide {
    std::size_t nonFinite = 0; // GPU: probe pixels; half: fragments
    std::size_t specular = 0;  // covered pixels > 8 steps brighter than the same without specular
    std::size_t unlit = 0;     // covered pixels at the ambient level where the diffuse should show
};
struct DistanceMeasure {
    std::size_t covered = 0, lit = 0; // lit: the diffuse shows (the double render without specular)
    DistanceSide highp;               // egl, highp: where the highlight is
    std::map<std::string, DistanceSide> guarded, unguarded; // egl, osmesa, half
};

DistanceSide compareToDiffuseOnly(const Image& image, const Image& diffuseOnly) {
    DistanceSide side;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const Rgba8 p = image.at(x, y), q = diffuseOnly.at(x, y);
            if (p.a == 0 || q.a == 0) continue;
            side.specular += maxChannel(p) > maxChannel(q) + 8;
            side.unlit += maxChannel(p) <= 27 && maxChannel(q) > 40; // ambient is 0.1 x 255
        }
    return side;
}

DistanceMeasure measureDistance(double d) {
    CaseSetup s = distanceCase(d);
    DistanceMeasure m;
    const Frame highp = resolveFrame(s.scene, s.settings);
    s.settings.specular = vec3(0.0f);
    const Image diffuseOnly = renderCpu(s.scene, resolveFrame(s.scene, s.settings));
    s.settings.specular.reset();
    for (int y = 0; y < diffuseOnly.height(); ++y)
        for (int x = 0; x < diffuseOnly.width(); ++x) {
            m.covered += diffuseOnly.at(x, y).a != 0;
            m.lit += diffuseOnly.at(x, y).a != 0 && maxChannel(diffuseOnly.at(x, y)) > 40;
        }
    m.highp = compareToDiffuseOnly(renderGpu(gpu::Backend::Egl, s.scene, highp), diffuseOnly);
    s.settings.precision = Precision::Mediump;
    for (bool guards : {true, false}) {
        Frame frame = resolveFrame(s.scene, s.settings);
        frame.undefinedGuards = guards;
        auto& sides = guards ? m.guarded : m.unguarded;
        for (gpu::Backend backend : gpuBackends()) {
            DistanceSide& side = sides[toString(backend)];
            side = compareToDiffuseOnly(renderGpu(backend, s.scene, frame), diffuseOnly);
            side.nonFinite = gpuNonFinitePixels(backend, s.scene, frame);
        }
        ref::RefStatistics statistics;
        const Image half = renderCpu(s.scene, frame, &statistics, ref::RefPrecision::Half);
        sides["half"] = compareToDiffuseOnly(half, diffuseOnly);
        sides["half"].nonFinite = statistics.nonFiniteFragments;
    }
    return m;
}

class MediumpDistance : public ::testing::TestWithParam<double> {};

TEST_P(MediumpDistance, GuardsKeepPixelsFiniteAndTheHighlightGoesPast256) {
    const double d = GetParam();
    const DistanceMeasure m = measureDistance(d);
    // From the geometry: points seen lie 0.9 d .. d from the eye, 0.23 d .. 0.43 d from the light.
    const bool within = d < kHalfOverflowDistance;
    const bool viewOverflows = 0.9 * d > kHalfOverflowDistance;   // dot(P, P) = Inf everywhere
    const bool lightWithin = 0.43 * d < kHalfOverflowDistance;    // dot(L, L) finite everywhere
    const bool lightOverflows = 0.23 * d > kHalfOverflowDistance; // dot(L, L) = Inf everywhere
    const bool lightOverflowsSomewhere = 0.43 * d > kHalfOverflowDistance;
    ASSERT_GT(m.highp.specular, 20u) << "highp shows a highlight";
    ASSERT_GT(m.lit, m.covered / 2);
    for (const auto& [who, side] : m.guarded) {
        std::cout << "d " << d << " guarded " << who << ": non-finite " << side.nonFinite
                  << ", specular " << side.specular << " (highp " << m.highp.specular << "), unlit "
                  << side.unlit << " of " << m.lit << " lit\n";
        EXPECT_EQ(side.nonFinite, 0u) << who << ": NaN/Inf reaches the colour with the guards";
        // The guard finds dot(P, P) = Inf: V unusable, no specular; dot(L, L) = Inf: the
        // light is dropped, ambient only.
        if (within) {
            EXPECT_GT(side.specular, m.highp.specular / 2) << who << ": the highlight survives";
        }
        if (viewOverflows) {
            EXPECT_EQ(side.specular, 0u) << who;
        }
        if (lightWithin) {
            EXPECT_EQ(side.unlit, 0u) << who;
        }
        if (lightOverflows) {
            EXPECT_EQ(side.unlit, m.lit) << who;
        }
    }
    for (const auto& [who, side] : m.unguarded) {
        std::cout << "d " << d << " unguarded " << who << ": non-finite " << side.nonFinite
                  << ", specular " << side.specular << ", unlit " << side.unlit << '\n';
        if (within) {
            EXPECT_EQ(side.nonFinite, 0u) << who;
            EXPECT_GT(side.specular, m.highp.specular / 2) << who;
        }
        // Unguarded, V = P * inversesqrt(Inf) = 0 exactly, so R.V = 0: the highlight is lost
        // the same way, by accident.
        if (viewOverflows) {
            EXPECT_EQ(side.specular, 0u) << who;
        }
        // Where dot(L, L) = Inf, L = 0 and R = reflect(0, N) = 0, normalize(R) = 0 * Inf = NaN.
        // The emulation's max (half.h) passes the NaN on; llvmpipe's max(NaN, 0) is 0, so the
        // GPU stays finite (reported, not asserted: that is Mesa's choice, not GLSL's).
        if (who == "half" && lightOverflowsSomewhere) {
            EXPECT_GT(side.nonFinite, 0u) << "the unguarded breakdown";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Distances, MediumpDistance, ::testing::ValuesIn(kDistances),
                         [](const ::testing::TestParamInfo<double>& p) {
                             return fmt::format("d{:.0f}", p.param);
                         });

// --- docs/extremes.md -------------------------------------------------------------------

std::string agreementCell(const Agreement& a) {
    return fmt::format("{:.2f}% / {} / {} ({})", a.withinOnePercent(), a.maxDifference, a.offByMore,
                       a.coverageMismatch);
}

int writeReport(const fs::path& path) {
    std::ostringstream table;
    table << "| case | mode | cpu: fragments, NaN/Inf (vertices) | ";
    for (gpu::Backend b : gpuBackends())
        table << toString(b) << ": within 1 / max / >1 (coverage) | " << toString(b)
              << " NaN px | ";
    table << "result | what happens, why |\n|---|---|---|";
    for (std::size_t i = 0; i < gpuBackends().size(); ++i)
        table << "---|---|";
    table << "---|---|\n";
    for (const ExtremeCase& c : allCases())
        for (ShadingMode mode : kAllShadingModes) {
            const CaseResult r = runCase(c, mode);
            bool ok = r.statistics.nonFiniteFragments == 0;
            table << "| " << c.name << " | " << toString(mode) << " | " << r.statistics.fragments
                  << ", " << r.statistics.nonFiniteFragments << " ("
                  << r.statistics.nonFiniteVertices << ") | ";
            for (const Outcome& o : r.gpu) {
                ok = ok && o.nonFinite == 0 &&
                     checkAgreement(o.agreement, c.tolerance(mode)).empty();
                table << agreementCell(o.agreement) << " | " << o.nonFinite << " | ";
            }
            std::string note;
            if (c.check) {
                note = c.check(r, mode);
                ok = ok && !::testing::Test::HasFailure();
            }
            table << (ok ? "pass" : "FAIL") << " | " << c.what
                  << (note.empty() ? "" : ". Measured: " + note)
                  << (c.toleranceReason != "tests/pixel tolerance"
                          ? ". Tolerance: " + c.toleranceReason
                          : "")
                  << " |\n";
            std::cerr << c.name << " " << toString(mode) << '\n';
        }
    std::ostringstream half;
    half << "| case | half emulation vs llvmpipe mediump: within 1 / max / >1 | double vs llvmpipe "
            "mediump | llvmpipe highp vs double | llvmpipe mediump pixels != highp | what |\n"
            "|---|---|---|---|---|---|\n";
    for (const MediumpCase& c : mediumpCases()) {
        const CaseSetup s = c.build();
        const MediumpMeasure m = measureMediump(s.scene, s.settings, gpu::Backend::Egl);
        half << "| " << c.name << " | " << agreementCell(m.emulationVsGpu) << " | "
             << agreementCell(m.doubleVsGpu) << " | " << agreementCell(m.highpVsDouble) << " | "
             << m.mediumpPixelsChanged << " | " << c.what << " |\n";
    }
    std::ostringstream far;
    far << "| eye distance d | points seen: from the eye / from the light | highp: specular px, "
           "lit px | guarded: NaN / specular / unlit px | unguarded: NaN / specular / unlit px |\n"
           "|---|---|---|---|---|\n";
    for (double d : kDistances) {
        const DistanceMeasure m = measureDistance(d);
        const auto cells = [](const std::map<std::string, DistanceSide>& sides) {
            std::string cell;
            for (const auto& [who, side] : sides)
                cell += fmt::format("{}{} {} / {} / {}", cell.empty() ? "" : "; ", who,
                                    side.nonFinite, side.specular, side.unlit);
            return cell;
        };
        far << fmt::format("| {:g} | {:g} .. {:g} / {:g} .. {:g} | {}, {} | {} | {} |\n", d,
                           0.9 * d, d, 0.23 * d, 0.43 * d, m.highp.specular, m.lit,
                           cells(m.guarded), cells(m.unguarded));
    }
    std::ifstream in(path);
    std::string doc((std::istreambuf_iterator<char>(in)), {});
    const auto replaceBetween = [&](const std::string& tag, const std::string& body) {
        const std::string begin = "<!-- " + tag + " begin -->", end = "<!-- " + tag + " end -->";
        const auto b = doc.find(begin), e = doc.find(end);
        if (b == std::string::npos || e == std::string::npos)
            doc += "\n" + begin + "\n" + body + end + "\n";
        else
            doc.replace(b, e - b, begin + "\n" + body);
    };
    replaceBetween("matrix", table.str());
    replaceBetween("mediump", half.str());
    replaceBetween("mediump-distance", far.str());
    std::ofstream(path) << doc;
    std::cout << "wrote " << path.string() << '\n';
    return 0;
}

} // namespace
} // namespace shadelab

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    int result = -1;
    for (int i = 1; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--report") == 0) result = shadelab::writeReport(argv[i + 1]);
    if (result < 0) result = RUN_ALL_TESTS();
    shadelab::releaseGpuSides();
    return result;
}
