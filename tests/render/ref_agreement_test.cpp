// The CPU reference against llvmpipe (label render): each case renders one scene both ways and
// holds the difference to the target of docs/reference.md, printing the measured distribution.
#include <chrono>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "compare/agreement.h"
#include "gpu/platform/context.h"
#include "gpu/renderer.h"
#include "ref/color_output.h"
#include "ref/reference_renderer.h"
#include "scene/gltf_loader.h"
#include "scene/procedural.h"
#include "shading/frame.h"

namespace shadelab {
// The measure the pixel suites use (compare/agreement.h); the fixture below is also called
// Agreement, after its ctest names.
using AgreementStats = shadelab::Agreement;
namespace {

#ifndef SHADELAB_SOURCE_DIR
#error "SHADELAB_SOURCE_DIR must name the project root"
#endif

std::filesystem::path asset(const char* name) {
    return std::filesystem::path(SHADELAB_SOURCE_DIR) / "assets" / name;
}

Scene loadAsset(const char* name) { return loadGltf(asset(name)).scene; }

Scene sphereScene(int segments, int rings) {
    Scene scene;
    scene.meshes.push_back(procedural::uvSphere(segments, rings));
    scene.instances.push_back({});
    return scene;
}

class Agreement : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        context_ = gpu::createHeadlessContext(gpu::Backend::Egl);
        renderer_ = std::make_unique<gpu::Renderer>(*context_);
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        context_.reset();
    }

    static Image gpuImage(const Scene& scene, const Frame& frame) {
        renderer_->setScene(scene);
        return renderer_->render(frame);
    }

    static AgreementStats measure(const Scene& scene, const Frame& frame,
                                  ref::RefPrecision precision, const char* name) {
        auto start = std::chrono::steady_clock::now();
        const Image gpu = gpuImage(scene, frame);
        const double gpuMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        start = std::chrono::steady_clock::now();
        const Image cpu = ref::renderReference(scene, frame, {precision, 0});
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        const AgreementStats diff = measureAgreement(gpu, cpu);
        std::printf("[%s, %s, ref %.1f ms, llvmpipe %.1f ms] %s\n", name,
                    precision == ref::RefPrecision::Double ? "double" : "float", ms, gpuMs,
                    diff.summary().c_str());
        return diff;
    }

    // The target: identical coverage but for isolated edge pixels, within one unorm step on
    // 99.95% of the pixels, never more than 3 away from the silhouette.
    static void expectAgreement(const Scene& scene, const Frame& frame, const char* name,
                                std::size_t maxCoverageMismatch, int maxInteriorDiff = 3,
                                double withinOnePercent = 99.95) {
        for (ref::RefPrecision precision : {ref::RefPrecision::Double, ref::RefPrecision::Float}) {
            const AgreementStats diff = measure(scene, frame, precision, name);
            EXPECT_LE(diff.coverageMismatch, maxCoverageMismatch) << name;
            EXPECT_LE(diff.maxDifferenceAwayFromEdges, maxInteriorDiff) << name;
            EXPECT_GE(diff.withinOnePercent(), withinOnePercent) << name;
        }
    }

    static Frame frameFor(const Scene& scene, ShadingMode mode) {
        RenderSettings settings;
        settings.mode = mode;
        // Alpha 0: the coverage of both images is told by alpha (see compare/agreement.h).
        settings.background.a = 0.0f;
        return resolveFrame(scene, settings);
    }

    static std::unique_ptr<gpu::Context> context_;
    static std::unique_ptr<gpu::Renderer> renderer_;
};
std::unique_ptr<gpu::Context> Agreement::context_;
std::unique_ptr<gpu::Renderer> Agreement::renderer_;

TEST_F(Agreement, Sphere64x32AllModes) {
    const Scene scene = sphereScene(64, 32);
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8);
}

TEST_F(Agreement, Sphere16x8AllModes) {
    const Scene scene = loadAsset("sphere.gltf");
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8);
}

TEST_F(Agreement, Cube) {
    const Scene scene = loadAsset("cube.gltf");
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8);
}

TEST_F(Agreement, Torus) {
    const Scene scene = loadAsset("torus.gltf");
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8);
}

TEST_F(Agreement, Teapot) {
    const Scene scene = loadAsset("teapot.gltf");
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 16);
}

// The checker plane with its glTF sampler (LINEAR / LINEAR_MIPMAP_LINEAR, REPEAT). With
// llvmpipe's level of detail (docs/reference.md) it meets the full target; with the exact
// log2 of GL's formula 0.05% of the pixels were two steps off.
TEST_F(Agreement, TexturedPlanePerspective) {
    const Scene scene = loadAsset("plane.gltf");
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8, 1);
}

// The same plane sampled NEAREST / NEAREST (no filtering, no mipmaps): separates the texture
// coordinates and level of detail from the filter arithmetic.
TEST_F(Agreement, TexturedPlaneNearest) {
    Scene scene = loadAsset("plane.gltf");
    for (Texture& texture : scene.textures)
        texture.sampler.magFilter = texture.sampler.minFilter = 0x2600;
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8, 1);
}

// LINEAR without mipmaps: the bilinear filter alone.
TEST_F(Agreement, TexturedPlaneLinearNoMipmaps) {
    Scene scene = loadAsset("plane.gltf");
    for (Texture& texture : scene.textures)
        texture.sampler.magFilter = texture.sampler.minFilter = 0x2601;
    expectAgreement(scene, frameFor(scene, ShadingMode::Phong), "phong", 8, 1);
}

// A non-power-of-two texture (the checker cropped to 203 x 117), so the mip chain passes odd
// sizes (203 -> 101 -> 50 -> 25 -> 12, 117 -> 58 -> 29 -> 14 -> 7 -> 3 -> 1), which
// glGenerateMipmap filters with uneven weights.
TEST_F(Agreement, TexturedPlaneNpotMipmaps) {
    Scene scene = loadAsset("plane.gltf");
    for (Image& image : scene.images) {
        Image cropped(203, 117);
        for (int y = 0; y < cropped.height(); ++y)
            for (int x = 0; x < cropped.width(); ++x)
                cropped.set(x, y, image.at(x, y));
        image = cropped;
    }
    expectAgreement(scene, frameFor(scene, ShadingMode::Phong), "phong", 8, 1);
}

// BLEND over OPAQUE: a half-transparent sphere in front of a cube, drawn after it with depth
// writes off, blended SRC_ALPHA, ONE_MINUS_SRC_ALPHA.
TEST_F(Agreement, BlendedSphereOverCube) {
    Scene scene;
    scene.meshes.push_back(procedural::cube(1.0f));
    scene.meshes.push_back(procedural::uvSphere(32, 16, 0.8f));
    Material glass;
    glass.baseColorFactor = vec4(0.2f, 0.6f, 1.0f, 0.5f);
    glass.alphaMode = AlphaMode::Blend;
    scene.materials.push_back(glass);
    scene.meshes[1].material = 0;
    scene.instances.push_back({1, glm::translate(dmat4(1.0), dvec3(0.6, 0.3, 1.2))});
    scene.instances.push_back({0, dmat4(1.0)});
    for (ShadingMode mode : kAllShadingModes)
        expectAgreement(scene, frameFor(scene, mode), toString(mode), 8);
}

// Negative control: the same comparison fails once the reference sees a light moved by 2%.
TEST_F(Agreement, MovedLightFailsTheTolerance) {
    const Scene scene = sphereScene(64, 32);
    const Frame frame = frameFor(scene, ShadingMode::Phong);
    Frame moved = frame;
    moved.lights[0].position *= vec4(1.02f, 1.0f, 1.0f, 1.0f);
    const Image gpu = gpuImage(scene, frame);
    const Image cpu = ref::renderReference(scene, moved);
    const AgreementStats diff = measureAgreement(gpu, cpu);
    std::printf("[moved light] %s\n", diff.summary().c_str());
    EXPECT_LT(diff.withinOnePercent(), 99.95);
}

// Negative control for coverage: the reference's image shifted by a quarter pixel to the
// right must fail the coverage bound of 8 mismatches.
TEST_F(Agreement, QuarterPixelShiftFailsTheCoverageBound) {
    const Scene scene = sphereScene(64, 32);
    const Frame frame = frameFor(scene, ShadingMode::Phong);
    Frame shifted = frame;
    shifted.clipFromEye =
        glm::translate(dmat4(1.0), dvec3(0.5 / frame.width, 0.0, 0.0)) * frame.clipFromEye;
    const Image gpu = gpuImage(scene, frame);
    const Image cpu = ref::renderReference(scene, shifted);
    const AgreementStats diff = measureAgreement(gpu, cpu);
    std::printf("[shifted 1/4 pixel] %s\n", diff.summary().c_str());
    EXPECT_GT(diff.coverageMismatch, 8u);
}

} // namespace
} // namespace shadelab
