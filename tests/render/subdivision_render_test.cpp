// Gouraud on a subdivided mesh converges to the lecture's Phong shading of the original mesh
// (the candidates of `--mode auto`), on the GPU and on the CPU reference alike, because each
// new vertex carries Phong's interpolated, unrenormalised normal; and the subdivided mesh
// covers the pixels the original covers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "choice/refine.h"
#include "core/error.h"
#include "ref/reference_renderer.h"
#include "scene/normals.h"
#include "scene/procedural.h"
#include "scene/subdivision.h"
#include "shading/drawing_choice.h"
#include "support/render_helpers.h"

namespace shadelab {
namespace {

Scene sphereScene(Mesh mesh) {
    Scene scene;
    Material material;
    material.baseColorFactor = vec4(0.9f, 0.45f, 0.2f, 1.0f);
    scene.materials.push_back(material);
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    // A non-uniform scale, so that normalising before or after the normal matrix differs.
    scene.instances.push_back({0, glm::scale(dmat4(1.0), dvec3(1.0, 0.8, 1.2))});
    return scene;
}

// The sphere twice, side by side (the right one raised by `rightRaise`), and a frame size that
// shows both without either reaching the middle column.
Scene twoSpheres(Mesh mesh, double rightRaise = 0.0) {
    Scene scene = sphereScene(std::move(mesh));
    scene.instances = {{0, glm::translate(dmat4(1.0), dvec3(-1.5, 0, 0))},
                       {0, glm::translate(dmat4(1.0), dvec3(1.5, rightRaise, 0))}};
    return scene;
}
RenderSettings wideSettings() {
    RenderSettings settings;
    settings.width = 240;
    settings.height = 120;
    return settings;
}

struct Difference {
    int largest = 0;         // the largest channel difference where both images drew
    std::size_t onlyOne = 0; // pixels drawn in only one of them
};

Difference coveredDifference(const Image& a, const Image& b, Rgba8 background) {
    Difference d;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba8 p = a.at(x, y), q = b.at(x, y);
            const bool inA = p != background, inB = q != background;
            if (inA != inB) {
                ++d.onlyOne;
            } else if (inA) {
                d.largest = std::max({d.largest, std::abs(p.r - q.r), std::abs(p.g - q.g),
                                      std::abs(p.b - q.b), std::abs(p.a - q.a)});
            }
        }
    return d;
}

// The Gouraud image of the sphere cut `level` times per edge, against Phong of the uncut one.
class Convergence : public ::testing::TestWithParam<const char*> {
protected:
    Image render(const Scene& scene, const Frame& frame) {
        if (std::string(GetParam()) == "cpu") return ref::renderReference(scene, frame, {});
        if (!context_) context_ = test::contextOrSkip(gpu::Backend::Egl);
        return test::renderOn(*context_, scene, frame);
    }
    std::unique_ptr<gpu::Context> context_;
};

TEST_P(Convergence, GouraudOnTheSubdividedMeshFallsToPhongsOneStepFloor) {
    const Mesh coarse = withNormals(procedural::uvSphere(8, 6), NormalSource::File);
    const Scene original = sphereScene(coarse);
    RenderSettings settings;
    settings.width = 200;
    settings.height = 150;
    settings.mode = ShadingMode::Phong;
    const Frame phongFrame = resolveFrame(original, settings);
    const Image phong = render(original, phongFrame);
    settings.mode = ShadingMode::Gouraud;
    const Frame gouraudFrame = resolveFrame(original, settings);
    const Rgba8 background = phong.at(0, 0); // the camera frames the sphere with a margin
    ASSERT_EQ(phong.at(phong.width() - 1, phong.height() - 1), background);
    const dmat3 normalMatrix =
        instanceMatrices(gouraudFrame, original.instances[0]).normalEyeFromModel;

    std::vector<int> errors;
    for (int level : {1, 2, 4, 8, 16, 32, 64}) {
        const std::vector<int> levels(coarse.triangleCount(), level);
        const Scene cut = sphereScene(subdivide(coarse, levels, normalMatrix, false).mesh);
        const Difference d = coveredDifference(render(cut, gouraudFrame), phong, background);
        errors.push_back(d.largest);
        EXPECT_LE(d.onlyOne, phong.width() * phong.height() / 10000) << "level " << level;
    }
    ::testing::Test::RecordProperty("largestByLevel", ::testing::PrintToString(errors));
    EXPECT_GT(errors.front(), 20) << ::testing::PrintToString(
        errors); // the coarse mesh misses the highlight
    for (std::size_t i = 1; i < errors.size(); ++i)
        EXPECT_LE(errors[i], std::max(errors[i - 1], 1))
            << "does not fall: " << ::testing::PrintToString(errors);
    EXPECT_LE(errors.back(), 1) << "errors by level: " << ::testing::PrintToString(errors);

    // The trap the lecture sets: renormalised at each new vertex, as gouraud.vert does for a
    // mesh's own normals, Gouraud converges to something else (Phong's normal is shorter inside
    // a coarse triangle, so Phong is darker there) and stays steps away however fine the cut.
    const std::vector<int> levels(coarse.triangleCount(), 32);
    Mesh renormalised = subdivide(coarse, levels, normalMatrix, false).mesh;
    renormalised.normalsAsInterpolated = false;
    const Difference trap =
        coveredDifference(render(sphereScene(renormalised), gouraudFrame), phong, background);
    EXPECT_GT(trap.largest, 3) << "renormalising should not converge to Phong";
}

INSTANTIATE_TEST_SUITE_P(Backends, Convergence, ::testing::Values("egl", "cpu"),
                         [](const auto& test) { return std::string(test.param); });

// Frame::instanceModes: each instance in its own mode, exactly as a frame of that mode draws it.
class InstanceModes : public Convergence {};

TEST_P(InstanceModes, EachInstanceIsDrawnInItsOwnModeAsAFrameOfThatModeDrawsIt) {
    const Scene scene = twoSpheres(withNormals(procedural::uvSphere(12, 8), NormalSource::File));
    RenderSettings settings = wideSettings();
    settings.mode = ShadingMode::Flat;
    const Frame flatFrame = resolveFrame(scene, settings);
    settings.mode = ShadingMode::Phong;
    const Frame phongFrame = resolveFrame(scene, settings);
    Frame mixed = phongFrame;
    mixed.instanceModes = {ShadingMode::Flat, ShadingMode::Phong};
    const Image flat = render(scene, flatFrame), phong = render(scene, phongFrame),
                both = render(scene, mixed);
    const int half = both.width() / 2; // the spheres do not reach the middle column
    int leftDiffersFromFlat = 0, rightDiffersFromPhong = 0, leftDiffersFromPhong = 0;
    for (int y = 0; y < both.height(); ++y)
        for (int x = 0; x < both.width(); ++x) {
            if (x < half) {
                leftDiffersFromFlat += both.at(x, y) != flat.at(x, y);
                leftDiffersFromPhong += both.at(x, y) != phong.at(x, y);
            } else {
                rightDiffersFromPhong += both.at(x, y) != phong.at(x, y);
            }
        }
    EXPECT_EQ(leftDiffersFromFlat, 0);
    EXPECT_EQ(rightDiffersFromPhong, 0);
    EXPECT_GT(leftDiffersFromPhong, 100) << "the left sphere must look flat, not Phong";
}

INSTANTIATE_TEST_SUITE_P(Backends, InstanceModes, ::testing::Values("egl", "cpu"),
                         [](const auto& test) { return std::string(test.param); });

// withChoices: the scene and frame that draw each instance as chosen, pixel for pixel what the
// same drawing built by hand gives.
class Choices : public Convergence {};

TEST_P(Choices, EachInstanceIsDrawnAsChosenSubdividedOrNot) {
    const Mesh sphere = withNormals(procedural::uvSphere(8, 6), NormalSource::File);
    const Scene scene = twoSpheres(sphere);
    const Frame phongFrame = resolveFrame(scene, wideSettings());
    const std::vector<DrawingChoice> choices = {
        {ShadingMode::Gouraud, std::vector<int>(sphere.triangleCount(), 8)},
        {ShadingMode::Flat, {}}};
    Frame chosenFrame = phongFrame;
    const Scene chosen = withChoices(scene, chosenFrame, choices);
    ASSERT_EQ(chosen.meshes.size(), 2u); // the original and instance 0's own cut copy
    EXPECT_EQ(chosen.instances[0].mesh, 1);
    EXPECT_EQ(chosen.instances[1].mesh, 0);
    EXPECT_EQ(chosenFrame.instanceModes,
              (std::vector<ShadingMode>{ShadingMode::Gouraud, ShadingMode::Flat}));
    EXPECT_EQ(chosen.meshes[1].triangleCount(), sphere.triangleCount() * 64);

    // By hand: instance 0's mesh cut with its own normal matrix, drawn in Gouraud; instance 1 flat.
    Scene left = scene;
    left.meshes[0] = subdivide(scene.meshes[0], choices[0].levels,
                               instanceMatrices(phongFrame, scene.instances[0]).normalEyeFromModel,
                               samplesTexture(scene, scene.meshes[0]))
                         .mesh;
    Frame gouraudFrame = phongFrame, flatFrame = phongFrame;
    gouraudFrame.mode = ShadingMode::Gouraud;
    flatFrame.mode = ShadingMode::Flat;
    const Image image = render(chosen, chosenFrame), byHandLeft = render(left, gouraudFrame),
                byHandRight = render(scene, flatFrame), phong = render(scene, phongFrame);
    int differsLeft = 0, differsRight = 0, differsFromPhong = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            if (x < image.width() / 2)
                differsLeft += image.at(x, y) != byHandLeft.at(x, y);
            else
                differsRight += image.at(x, y) != byHandRight.at(x, y);
            differsFromPhong += image.at(x, y) != phong.at(x, y);
        }
    EXPECT_EQ(differsLeft, 0);
    EXPECT_EQ(differsRight, 0);
    EXPECT_GT(differsFromPhong, 100);

    const std::vector<DrawingChoice> tooFew = {choices[0]};
    EXPECT_THROW(withChoices(scene, chosenFrame, tooFew), Error);
}

INSTANTIATE_TEST_SUITE_P(Backends, Choices, ::testing::Values("egl", "cpu"),
                         [](const auto& test) { return std::string(test.param); });

// RefOptions::sources: the instance and triangle under each pixel, where --mode auto's oracle
// attributes differences. Each drawn pixel's centre lies in the triangle it names, projected
// with the frame's matrices; background pixels name nothing; asking does not change the image.
TEST(PixelSources, NameTheInstanceAndTheTriangleUnderEachPixel) {
    const Scene scene =
        twoSpheres(withNormals(procedural::uvSphere(12, 8), NormalSource::File), 0.3);
    const Frame frame = resolveFrame(scene, wideSettings());
    std::vector<ref::PixelSource> sources;
    ref::RefOptions options;
    options.sources = &sources;
    const Image image = ref::renderReference(scene, frame, options);
    EXPECT_EQ(image, ref::renderReference(scene, frame));
    ASSERT_EQ(sources.size(), static_cast<std::size_t>(image.width()) * image.height());
    const Rgba8 background = image.at(0, 0);
    std::size_t drawn[2] = {0, 0}, outside = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const ref::PixelSource s = sources[static_cast<std::size_t>(y) * image.width() + x];
            ASSERT_EQ(s.instance == ref::kNoSource, image.at(x, y) == background) << x << "," << y;
            if (s.instance == ref::kNoSource) continue;
            ASSERT_LT(s.instance, 2u);
            ++drawn[s.instance];
            const Instance& instance = scene.instances[s.instance];
            const Mesh& mesh = scene.meshes[instance.mesh];
            ASSERT_LT(s.triangle, mesh.triangleCount());
            dvec2 p[3];
            for (int c = 0; c < 3; ++c)
                p[c] = test::projectToImage(
                    frame,
                    dvec3(instance.worldFromModel *
                          dvec4(dvec3(mesh.positions[mesh.indices[3 * s.triangle + c]]), 1.0)));
            const dvec2 centre(x + 0.5, y + 0.5);
            const auto edge = [](dvec2 a, dvec2 b, dvec2 q) {
                return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
            };
            const double e0 = edge(p[0], p[1], centre), e1 = edge(p[1], p[2], centre),
                         e2 = edge(p[2], p[0], centre);
            const double eps = 1e-3 * std::abs(edge(p[0], p[1], p[2]));
            const bool inside =
                (e0 >= -eps && e1 >= -eps && e2 >= -eps) || (e0 <= eps && e1 <= eps && e2 <= eps);
            outside += !inside;
        }
    EXPECT_GT(drawn[0], 1000u);
    EXPECT_GT(drawn[1], 1000u);
    EXPECT_EQ(outside, 0u);
}

// choice::refineGouraud: Gouraud within the budget of Phong by cutting finer only the
// triangles over it, measured on the backend itself, in fewer triangles than a uniform cut.
class Refine : public Convergence {};

TEST_P(Refine, ReachesTheBudgetWithFewerTrianglesThanAUniformCut) {
    const Scene scene = sphereScene(withNormals(procedural::uvSphere(8, 6), NormalSource::File));
    RenderSettings settings;
    settings.width = 200;
    settings.height = 150;
    const Frame phongFrame = resolveFrame(scene, settings);
    const choice::DrawScene draw = [&](const Scene& s, const Frame& f) { return render(s, f); };
    const choice::PhongReference reference = choice::phongReference(scene, phongFrame, draw);
    const std::size_t original = scene.meshes[0].triangleCount();
    for (int budget : {2, 8}) {
        const choice::Refinement r =
            choice::refineGouraud(scene, phongFrame, 0, budget, reference, draw);
        ASSERT_TRUE(r.withinBudget) << "budget " << budget;
        EXPECT_LE(r.measurement.largest, budget);
        EXPECT_GT(r.rounds, 1); // the mesh as it is misses the highlight by far
        EXPECT_LE(r.measurement.coveredInOneOnly, r.measurement.pixels / 1000);
        // A uniform cut needs level 32 for 2 steps here (Convergence's table): 1,024 x.
        if (budget == 2) {
            EXPECT_LT(r.measurement.triangles, original * 1024 / 4);
        }
        EXPECT_GT(r.measurement.triangles, original);
        ::testing::Test::RecordProperty("budget" + std::to_string(budget) + "Triangles",
                                        std::to_string(r.measurement.triangles));
    }
    // Measuring Phong itself against the reference gives nothing: the measurement is sound.
    const choice::Measurement phong = choice::measure(
        scene, phongFrame, 0, DrawingChoice{ShadingMode::Phong, {}}, reference, draw);
    EXPECT_EQ(phong.largest, 0);
    EXPECT_GT(phong.pixels, 5000u);
}

INSTANTIATE_TEST_SUITE_P(Backends, Refine, ::testing::Values("egl", "cpu"),
                         [](const auto& test) { return std::string(test.param); });

} // namespace
} // namespace shadelab
