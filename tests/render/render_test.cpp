// What must be true of the pixels each backend draws, for each shading mode. Every backend
// here is Mesa's llvmpipe (EGL surfaceless and OSMesa), so they must also agree byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "scene/builtin_scene.h"
#include "scene/gltf_loader.h"
#include "scene/normals.h"
#include "scene/procedural.h"
#include "shading/lighting.h"
#include "support/render_helpers.h"

namespace shadelab {
namespace {

using gpu::Backend;
using test::luminance;
using test::projectToImage;

Scene oneMeshScene(Mesh mesh, Material material = {}) {
    Scene scene;
    scene.materials.push_back(material);
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

class RenderTest : public ::testing::TestWithParam<Backend> {
protected:
    void SetUp() override {
        context_ = test::contextOrSkip(GetParam());
        if (!context_) GTEST_SKIP() << toString(GetParam()) << " is not built";
    }
    Image render(const Scene& scene, const Frame& frame) {
        return test::renderOn(*context_, scene, frame);
    }
    std::unique_ptr<gpu::Context> context_;
};

// The unit sphere seen from (0, 0, 5).
RenderSettings sphereSettings(ShadingMode mode) {
    RenderSettings settings;
    settings.width = 320;
    settings.height = 240;
    settings.mode = mode;
    settings.eye = dvec3(0, 0, 5);
    settings.target = dvec3(0, 0, 0);
    settings.background = vec4(0.2f, 0.4f, 0.6f, 1.0f); // 51, 102, 153 exactly
    return settings;
}

TEST_P(RenderTest, BackgroundWhereNothingIsDrawn) {
    const Scene scene = builtinScene();
    for (ShadingMode mode : kAllShadingModes) {
        const Frame frame = resolveFrame(scene, sphereSettings(mode));
        const Image image = render(scene, frame);
        const dvec2 center = projectToImage(frame, dvec3(0));
        const double radius = glm::length(projectToImage(frame, dvec3(0, 1, 0)) - center);
        int background = 0, covered = 0;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const double d = glm::length(dvec2(x + 0.5, y + 0.5) - center);
                if (d > radius * 1.05 + 1.0) { // outside the sphere's silhouette
                    ASSERT_EQ(image.at(x, y), (Rgba8{51, 102, 153, 255})) << x << "," << y;
                    ++background;
                } else if (d < radius * 0.9 && image.at(x, y) != Rgba8{51, 102, 153, 255}) {
                    ++covered;
                }
            }
        EXPECT_GT(background, 1000) << toString(mode);
        EXPECT_GT(covered, 1000) << toString(mode) << ": the sphere was not drawn";
    }
}

// Specular only (no ambient, no diffuse): the brightest pixel is the highlight's peak, where
// R.V is largest. Predict that point on the true sphere with the C++ lighting model and project
// it; a 64 x 32 sphere is fine enough that Phong's interpolated normal is close to the true one.
TEST_P(RenderTest, PhongHighlightLandsAtThePredictedPixel) {
    Material white;
    const Scene scene = oneMeshScene(procedural::uvSphere(64, 32), white);
    RenderSettings settings = sphereSettings(ShadingMode::Phong);
    settings.ambient = vec3(0.0f);
    settings.diffuse = vec3(0.0f);
    settings.specular = vec3(1.0f);
    settings.shininess = 200.0f;
    settings.lightPositionEye = vec3(3.0f, 2.0f, 1.0f);
    settings.eye = dvec3(3.0, 2.0, 3.0); // off-axis, so uNMatrix is not the identity
    const Frame frame = resolveFrame(scene, settings);
    const dvec3 eyeWorld = dvec3(glm::inverse(frame.eyeFromWorld) * dvec4(0, 0, 0, 1));

    dvec3 best(0.0);
    double bestWeight = -1.0;
    for (int i = 0; i <= 400; ++i)
        for (int j = 0; j <= 800; ++j) { // the whole sphere, finely
            const double theta = glm::radians(180.0 * i / 400.0),
                         phi = glm::radians(360.0 * j / 800.0);
            const dvec3 normal(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                               std::cos(theta));
            if (glm::dot(normal, eyeWorld - normal) <= 0.0) continue; // not visible
            const dvec3 positionEye = dvec3(frame.eyeFromWorld * dvec4(normal, 1.0));
            const dvec3 normalEye = dmat3(frame.eyeFromWorld) * normal;
            const double w = phongLightWeighting(positionEye, normalEye, frame).x;
            if (w > bestWeight) bestWeight = w, best = normal;
        }
    const dvec2 predicted = projectToImage(frame, best);

    const Image image = render(scene, frame);
    int brightest = -1;
    dvec2 sum(0.0);
    int count = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const int l = luminance(image.at(x, y));
            if (l > brightest) brightest = l, sum = dvec2(0.0), count = 0;
            if (l == brightest) sum += dvec2(x + 0.5, y + 0.5), ++count;
        }
    const dvec2 measured = sum / static_cast<double>(count);
    EXPECT_LT(glm::length(measured - predicted), 2.0)
        << "highlight at " << measured.x << "," << measured.y << ", predicted " << predicted.x
        << "," << predicted.y;
    EXPECT_GT(brightest, 3 * 240); // the peak saturates: R.V reaches ~1 there
}

// Pixels well inside each projected triangle, for checking per-triangle colours.
std::vector<std::vector<Rgba8>> colorsInsideTriangles(const Image& image, const Scene& scene,
                                                      const Frame& frame) {
    const Mesh& mesh = scene.meshes[0];
    std::vector<std::vector<Rgba8>> out;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        dvec2 p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = projectToImage(frame, dvec3(mesh.positions[mesh.indices[t + k]]));
        const double area =
            (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        if (area >= 0.0) continue; // back-facing (image y points down: front faces have area < 0)
        std::vector<Rgba8> colors;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const dvec2 c(x + 0.5, y + 0.5);
                bool inside = true;
                for (int e = 0; e < 3 && inside; ++e) { // at least 1.5 px from every edge
                    const dvec2 a = p[e], b = p[(e + 1) % 3];
                    const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
                    inside = -cross / glm::length(b - a) > 1.5;
                }
                if (inside) colors.push_back(image.at(x, y));
            }
        if (colors.size() >= 4) out.push_back(std::move(colors));
    }
    return out;
}

TEST_P(RenderTest, FlatShadingGivesEachTriangleOneColour) {
    const Scene scene = builtinScene();
    const Frame flat = resolveFrame(scene, sphereSettings(ShadingMode::Flat));
    const auto triangles = colorsInsideTriangles(render(scene, flat), scene, flat);
    ASSERT_GT(triangles.size(), 40u); // of the ~110 facing the eye, those over ~4 pixels
    std::set<std::uint32_t> distinct;
    for (const auto& colors : triangles) {
        for (const Rgba8& c : colors)
            ASSERT_EQ(c, colors.front());
        distinct.insert(colors.front().r << 16 | colors.front().g << 8 | colors.front().b);
    }
    EXPECT_GT(distinct.size(), triangles.size() / 2); // and triangles differ from each other

    // The check can fail: Gouraud shading varies inside almost every triangle.
    const Frame gouraud = resolveFrame(scene, sphereSettings(ShadingMode::Gouraud));
    int varying = 0;
    for (const auto& colors : colorsInsideTriangles(render(scene, gouraud), scene, gouraud))
        varying +=
            std::any_of(colors.begin(), colors.end(), [&](Rgba8 c) { return c != colors.front(); });
    EXPECT_GT(varying, static_cast<int>(triangles.size()) * 3 / 4);
}

// The lecture: Gouraud shading evaluates the model at the vertices only, so on a coarse sphere a
// highlight that falls inside a triangle is missed, while Phong shading draws it. At the
// vertices themselves both modes evaluate the same model and agree.
TEST_P(RenderTest, GouraudMissesTheHighlightThatPhongDraws) {
    const Scene scene = builtinScene(); // 16 x 8 segments
    RenderSettings settings = sphereSettings(ShadingMode::Phong);
    settings.shininess = 64.0f;
    // Light up and to the left; the peak of R.V falls inside a triangle, far from vertices.
    settings.lightPositionEye = vec3(-2.0f, 2.0f, 0.0f);
    const Frame phongFrame = resolveFrame(scene, settings);
    settings.mode = ShadingMode::Gouraud;
    const Frame gouraudFrame = resolveFrame(scene, settings);
    const Image phong = render(scene, phongFrame);
    const Image gouraud = render(scene, gouraudFrame);

    int phongPeak = 0, gouraudPeak = 0;
    for (int y = 0; y < phong.height(); ++y)
        for (int x = 0; x < phong.width(); ++x) {
            phongPeak = std::max(phongPeak, luminance(phong.at(x, y)));
            gouraudPeak = std::max(gouraudPeak, luminance(gouraud.at(x, y)));
        }
    EXPECT_GT(phongPeak - gouraudPeak, 60) << "phong " << phongPeak << ", gouraud " << gouraudPeak;

    // At vertex pixels away from the silhouette the two agree closely.
    const Mesh& mesh = scene.meshes[0];
    int compared = 0;
    double total = 0.0;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const dvec3 p(mesh.positions[v]);
        if (p.z < 0.5) continue; // facing the eye at (0,0,5) squarely
        const dvec2 pixel = projectToImage(phongFrame, p);
        const int x = static_cast<int>(pixel.x), y = static_cast<int>(pixel.y);
        const int difference = std::abs(luminance(phong.at(x, y)) - luminance(gouraud.at(x, y)));
        EXPECT_LE(difference, 3 * 12) << "vertex " << v;
        total += difference;
        ++compared;
    }
    ASSERT_GT(compared, 10);
    EXPECT_LT(total / compared, 3 * 4.0);
}

TEST_P(RenderTest, TextureIsUprightAndUnmirrored) {
    // A 2x2 texture, nearest filtering: red top-left, green top-right, blue bottom-left, white.
    Scene scene = oneMeshScene(procedural::plane(1, 1.0f));
    Image texels(2, 2);
    texels.set(0, 0, {255, 0, 0, 255});
    texels.set(1, 0, {0, 255, 0, 255});
    texels.set(0, 1, {0, 0, 255, 255});
    texels.set(1, 1, {255, 255, 255, 255});
    scene.images.push_back(texels);
    Texture texture;
    texture.image = 0;
    texture.sampler.magFilter = texture.sampler.minFilter = 0x2600; // GL_NEAREST
    scene.textures.push_back(texture);
    scene.materials[0].baseColorTexture = 0;

    RenderSettings settings;
    settings.width = settings.height = 64;
    settings.eye = dvec3(0, 3, 0); // looking down on the XZ plane, +Z towards the image bottom
    settings.target = dvec3(0, 0, 0);
    settings.up = dvec3(0, 0, -1);
    settings.fovYDegrees = 30.0;
    settings.ambient = vec3(1.0f);
    settings.diffuse = settings.specular = vec3(0.0f);
    const Image image = render(scene, resolveFrame(scene, settings));
    EXPECT_EQ(image.at(26, 26), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(image.at(38, 26), (Rgba8{0, 255, 0, 255}));
    EXPECT_EQ(image.at(26, 38), (Rgba8{0, 0, 255, 255}));
    EXPECT_EQ(image.at(38, 38), (Rgba8{255, 255, 255, 255}));
}

// The lecture's perspective distortion: screen-space interpolation equals perspective-correct
// interpolation where w is constant across a triangle (a plane seen head-on), and bends the
// texture where it is not (the same plane at a grazing angle).
TEST_P(RenderTest, ScreenSpaceInterpolationDistortsOnlyUnderPerspective) {
    LoadedScene loaded = loadGltf(SHADELAB_SOURCE_DIR "/assets/plane.gltf");
    Scene& scene = loaded.scene;
    scene.meshes[0] = withNormals(procedural::plane(1, 2.0f), NormalSource::File); // two triangles
    scene.meshes[0].material = 0;
    const auto differingPixels = [&](RenderSettings settings) {
        settings.width = 160;
        settings.height = 120;
        settings.interpolation = Interpolation::Perspective;
        const Image perspective = render(scene, resolveFrame(scene, settings));
        settings.interpolation = Interpolation::Screen;
        const Image screen = render(scene, resolveFrame(scene, settings));
        int differing = 0;
        for (int y = 0; y < perspective.height(); ++y)
            for (int x = 0; x < perspective.width(); ++x)
                differing += luminance(perspective.at(x, y)) != luminance(screen.at(x, y));
        return differing;
    };
    RenderSettings headOn;
    headOn.eye = dvec3(0, 5, 0);
    headOn.target = dvec3(0, 0, 0);
    headOn.up = dvec3(0, 0, -1);
    headOn.lightPositionEye = vec3(0.0f); // no specular variation to hide anything
    RenderSettings grazing = headOn;
    grazing.eye = dvec3(0, 0.6, 2.6);
    grazing.up = dvec3(0, 1, 0);
    for (ShadingMode mode : kAllShadingModes) {
        headOn.mode = grazing.mode = mode;
        EXPECT_LT(differingPixels(headOn), 160 * 120 / 500) << toString(mode); // rounding only
        EXPECT_GT(differingPixels(grazing), 160 * 120 / 20) << toString(mode);
    }
}

TEST_P(RenderTest, BackFacesAreCulledUnlessDoubleSided) {
    Mesh facingAway = procedural::plane(1, 1.0f); // faces +Y
    RenderSettings settings;
    settings.width = settings.height = 32;
    settings.eye = dvec3(0, -3, 0); // from below: we see its back
    settings.target = dvec3(0, 0, 0);
    settings.up = dvec3(0, 0, 1);
    settings.background = vec4(0, 0, 0, 1);
    settings.ambient = vec3(1.0f);
    Scene scene = oneMeshScene(facingAway);
    EXPECT_EQ(render(scene, resolveFrame(scene, settings)).at(16, 16), (Rgba8{0, 0, 0, 255}));
    scene.materials[0].doubleSided = true;
    EXPECT_EQ(render(scene, resolveFrame(scene, settings)).at(16, 16), (Rgba8{255, 255, 255, 255}));
}

TEST_P(RenderTest, MirroredInstancesStayVisible) {
    Scene scene = builtinScene();
    const Frame frame = resolveFrame(scene, sphereSettings(ShadingMode::Phong));
    const Image normal = render(scene, frame);
    scene.instances[0].worldFromModel = glm::scale(dmat4(1.0), dvec3(-1, 1, 1));
    const Image mirrored = render(scene, frame);
    // The sphere is symmetric: with the winding flip handled, coverage is the same.
    int differentCoverage = 0;
    for (int y = 0; y < normal.height(); ++y)
        for (int x = 0; x < normal.width(); ++x)
            differentCoverage += (normal.at(x, y) == Rgba8{51, 102, 153, 255}) !=
                                 (mirrored.at(x, y) == Rgba8{51, 102, 153, 255});
    EXPECT_LT(differentCoverage, 100);
}

TEST_P(RenderTest, BlendedSurfacesMixWithTheBackground) {
    Material glass;
    glass.baseColorFactor = vec4(1.0f, 1.0f, 1.0f, 0.5f);
    glass.alphaMode = AlphaMode::Blend;
    Scene scene = oneMeshScene(procedural::uvSphere(16, 8), glass);
    RenderSettings settings = sphereSettings(ShadingMode::Flat);
    settings.ambient = vec3(1.0f);
    settings.diffuse = settings.specular = vec3(0.0f);
    settings.background = vec4(0, 0, 0, 1);
    const Frame frame = resolveFrame(scene, settings);
    const dvec2 center = projectToImage(frame, dvec3(0));
    const Rgba8 c = render(scene, frame).at(static_cast<int>(center.x), static_cast<int>(center.y));
    // Only the front half is drawn (back faces culled): 0.5 x white over black.
    EXPECT_NEAR(c.r, 128, 1);
    scene.materials[0].alphaMode = AlphaMode::Opaque; // negative control
    EXPECT_EQ(render(scene, frame).at(static_cast<int>(center.x), static_cast<int>(center.y)).r,
              255);
}

TEST_P(RenderTest, SizesBeyondTheDriverLimitAreRefused) {
    const Scene scene = builtinScene();
    RenderSettings settings;
    settings.width = 100000;
    settings.height = 10;
    try {
        render(scene, resolveFrame(scene, settings));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("larger than this driver's limit"), std::string::npos)
            << e.what();
    }
}

std::string backendName(const ::testing::TestParamInfo<Backend>& backend) {
    return toString(backend.param);
}
INSTANTIATE_TEST_SUITE_P(Backends, RenderTest, ::testing::Values(Backend::Egl, Backend::Osmesa),
                         backendName);

// Both backends are llvmpipe underneath: the same scene must give the same bytes.
TEST(RenderBackends, EglAndOsmesaAgreeExactly) {
    auto egl = test::contextOrSkip(Backend::Egl);
    auto osmesa = test::contextOrSkip(Backend::Osmesa);
    if (!osmesa) GTEST_SKIP() << "osmesa is not built";
    const LoadedScene torus = loadGltf(SHADELAB_SOURCE_DIR "/assets/torus.gltf");
    for (ShadingMode mode : kAllShadingModes) {
        RenderSettings settings;
        settings.width = 200;
        settings.height = 150;
        settings.mode = mode;
        const Frame frame = resolveFrame(torus.scene, settings);
        EXPECT_EQ(test::renderOn(*egl, torus.scene, frame),
                  test::renderOn(*osmesa, torus.scene, frame))
            << toString(mode);
    }
}

// Mesa's EGL and OSMesa share one current context: creating the OSMesa context takes over the
// EGL one's calls until makeCurrent() gives them back (before it existed, the test above
// compared OSMesa with itself).
TEST(RenderBackends, EachContextDrawsInItsOwn) {
    auto egl = test::contextOrSkip(Backend::Egl);
    auto osmesa = test::contextOrSkip(Backend::Osmesa);
    if (!osmesa) GTEST_SKIP() << "osmesa is not built";
    const auto version = [](const gpu::Context& context) {
        return std::string(reinterpret_cast<const char*>(context.gl().GetString(GL_VERSION)));
    };
    // OSMesa, created last, is current for both function tables now.
    EXPECT_EQ(version(*egl).rfind("OpenGL ES", 0), std::string::npos);
    egl->makeCurrent();
    EXPECT_EQ(version(*egl).rfind("OpenGL ES", 0), 0u) << version(*egl);
    osmesa->makeCurrent();
    EXPECT_EQ(version(*osmesa).rfind("OpenGL ES", 0), std::string::npos) << version(*osmesa);
    // A Renderer makes its own context current: an egl render after osmesa's is on EGL.
    const LoadedScene sphere = loadGltf(SHADELAB_SOURCE_DIR "/assets/sphere.gltf");
    RenderSettings settings;
    settings.width = 64;
    settings.height = 48;
    test::renderOn(*egl, sphere.scene, resolveFrame(sphere.scene, settings));
    EXPECT_EQ(version(*egl).rfind("OpenGL ES", 0), 0u) << version(*egl);
}

// llvmpipe evaluates `precision mediump float` in 16-bit floats: the lecture's declaration
// changes the picture (slightly), which is why shadelab defaults to highp.
TEST(RenderPrecision, MediumpReallyDiffersFromHighpOnLlvmpipe) {
    auto context = test::contextOrSkip(Backend::Egl);
    Material white;
    const Scene scene = oneMeshScene(procedural::uvSphere(64, 32), white);
    RenderSettings settings = sphereSettings(ShadingMode::Phong);
    const Image highp = test::renderOn(*context, scene, resolveFrame(scene, settings));
    settings.precision = Precision::Mediump;
    const Image mediump = test::renderOn(*context, scene, resolveFrame(scene, settings));
    int differing = 0, maxDifference = 0;
    for (int y = 0; y < highp.height(); ++y)
        for (int x = 0; x < highp.width(); ++x) {
            const Rgba8 a = highp.at(x, y), b = mediump.at(x, y);
            const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
            differing += d > 0;
            maxDifference = std::max(maxDifference, d);
        }
    std::cout << "mediump vs highp: " << differing << " of " << highp.width() * highp.height()
              << " pixels differ, by up to " << maxDifference << "/255\n";
    EXPECT_GT(differing, 100);
    EXPECT_LT(maxDifference, 64); // still the same picture
}

} // namespace
} // namespace shadelab
