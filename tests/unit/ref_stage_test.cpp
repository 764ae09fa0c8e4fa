// Stage tests of the CPU reference pipeline (label unit: no GL). Each stage on its own, with
// the llvmpipe facts it must reproduce (docs/reference.md).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ref/clipping.h"
#include "ref/color_output.h"
#include "ref/interpolation.h"
#include "ref/rasterizer.h"
#include "ref/reference_renderer.h"
#include "ref/texture_sampling.h"
#include "scene/procedural.h"

namespace shadelab::ref {
namespace {

constexpr int kRepeat = 0x2901, kClampToEdge = 0x812F, kMirroredRepeat = 0x8370;

// Coverage counts of triangles given in window coordinates over a width x height target.
std::vector<int> coverageCounts(const std::vector<std::array<double, 6>>& triangles, int width,
                                int height) {
    std::vector<int> counts(static_cast<std::size_t>(width) * height, 0);
    for (const auto& t : triangles) {
        const double x[3] = {t[0], t[2], t[4]}, y[3] = {t[1], t[3], t[5]};
        const auto setup = setupCoverage(x, y, width, height);
        if (!setup) continue;
        for (int py = setup->minY; py <= setup->maxY; ++py)
            for (int px = setup->minX; px <= setup->maxX; ++px)
                if (setup->covers(px, py)) ++counts[static_cast<std::size_t>(py) * width + px];
    }
    return counts;
}

TEST(Rasterizer, PixelCentresAndFillRuleOnAnAxisAlignedSquare) {
    // Edges exactly on the centres 2.5 and 5.5: llvmpipe keeps the left and bottom (y up) ones.
    const auto counts =
        coverageCounts({{2.5, 2.5, 5.5, 2.5, 5.5, 5.5}, {2.5, 2.5, 5.5, 5.5, 2.5, 5.5}}, 8, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(counts[static_cast<std::size_t>(y) * 8 + x],
                      (x >= 2 && x <= 4 && y >= 2 && y <= 4) ? 1 : 0)
                << x << "," << y;
}

TEST(Rasterizer, SharedEdgesCoverEachPixelExactlyOnce) {
    // A fan of 8 triangles around a pixel centre, corners on pixel centres and in between:
    // every shared edge passes through sample points.
    const double cx = 8.5, cy = 8.5;
    const double ring[8][2] = {{14.5, 8.5}, {12.5, 14.5}, {8.5, 14.5}, {3.5, 12.5},
                               {2.5, 8.5},  {4.5, 3.5},   {8.5, 2.5},  {13.5, 3.0}};
    std::vector<std::array<double, 6>> fan;
    for (int i = 0; i < 8; ++i) {
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % 8];
        fan.push_back({cx, cy, a[0], a[1], b[0], b[1]});
    }
    const auto counts = coverageCounts(fan, 17, 17);
    int covered = 0;
    for (int c : counts) {
        EXPECT_LE(c, 1);
        covered += c;
    }
    EXPECT_EQ(counts[8 * 17 + 8], 1); // the shared centre vertex, on all eight triangles
    EXPECT_GT(covered, 80);
}

TEST(Rasterizer, SnapsToOneTwoHundredFiftySixthOfAPixel) {
    // A left edge just inside half a fixed-point step of the centre 2.5 snaps onto it (kept);
    // just beyond it snaps to 2.5 + 1/256 (the centre is outside).
    const auto withLeftEdge = [](double x0) {
        return coverageCounts({{x0, 2.5, 5.5, 2.5, 5.5, 5.5}, {x0, 2.5, 5.5, 5.5, x0, 5.5}}, 8,
                              8)[4 * 8 + 2];
    };
    EXPECT_EQ(withLeftEdge(2.5 + 1.0 / 512 - 1e-4), 1);
    EXPECT_EQ(withLeftEdge(2.5 + 1.0 / 512 + 1e-4), 0);
    EXPECT_EQ(snapToSubpixel(0.5 + 1.0 / 256), 1);
    EXPECT_EQ(snapToSubpixel(0.5f + 3.0f / 512), 2); // ties to even
}

TEST(Rasterizer, WindingOfTheSnappedArea) {
    const double x[3] = {1.0, 6.0, 1.0}, y[3] = {1.0, 1.0, 6.0};
    ASSERT_TRUE(setupCoverage(x, y, 8, 8));
    EXPECT_TRUE(setupCoverage(x, y, 8, 8)->counterClockwise);
    const double xCw[3] = {1.0, 1.0, 6.0}, yCw[3] = {1.0, 6.0, 1.0};
    EXPECT_FALSE(setupCoverage(xCw, yCw, 8, 8)->counterClockwise);
    // Collapses to zero area once snapped: dropped.
    const double xThin[3] = {1.0, 6.0, 6.0}, yThin[3] = {1.0, 1.0, 1.0 + 1.0 / 1024};
    EXPECT_FALSE(setupCoverage(xThin, yThin, 8, 8));
}

// A frame whose model space is clip space (identity matrices), colour = ambient.
Frame ndcFrame(int width, int height) {
    Frame frame;
    frame.width = width;
    frame.height = height;
    frame.mode = ShadingMode::Flat;
    frame.ambient = vec3(1.0f);
    LightEye light;
    light.position = vec4(0.0f, 0.0f, 1.0f, 0.0f);
    light.diffuse = light.specular = vec3(0.0f);
    frame.lights.push_back(light);
    frame.background = vec4(0.0f);
    return frame;
}

Scene triangleScene(std::vector<vec3> positions, dmat4 worldFromModel = dmat4(1.0)) {
    Scene scene;
    Mesh mesh;
    mesh.positions = std::move(positions);
    mesh.indices = {0, 1, 2};
    scene.meshes.push_back(mesh);
    scene.instances.push_back({0, worldFromModel});
    return scene;
}

int coveredPixels(const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            n += image.at(x, y).a != 0;
    return n;
}

TEST(Culling, BackFacesCulledAndMirroringFlipsTheFrontFace) {
    const Frame frame = ndcFrame(16, 16);
    const std::vector<vec3> ccw = {
        {-0.8f, -0.8f, -0.5f}, {0.8f, -0.8f, -0.5f}, {0.0f, 0.8f, -0.5f}};
    const std::vector<vec3> cw = {ccw[0], ccw[2], ccw[1]};
    EXPECT_GT(coveredPixels(renderReference(triangleScene(ccw), frame)), 50);
    EXPECT_EQ(coveredPixels(renderReference(triangleScene(cw), frame)), 0);
    // Mirrored in x: the counter-clockwise model triangle is clockwise on screen, and front
    // (glFrontFace(GL_CW)); the clockwise one is culled.
    const dmat4 mirror = glm::scale(dmat4(1.0), dvec3(-1.0, 1.0, 1.0));
    EXPECT_GT(coveredPixels(renderReference(triangleScene(ccw, mirror), frame)), 50);
    EXPECT_EQ(coveredPixels(renderReference(triangleScene(cw, mirror), frame)), 0);
    // doubleSided draws both.
    Scene twoSided = triangleScene(cw);
    twoSided.materials.push_back(Material{});
    twoSided.materials[0].doubleSided = true;
    twoSided.meshes[0].material = 0;
    EXPECT_GT(coveredPixels(renderReference(twoSided, frame)), 50);
}

ClipVertex<double> clipVertex(dvec4 position, double varying) {
    ClipVertex<double> v;
    v.positionClip = position;
    v.varyings[0] = varying;
    return v;
}

TEST(Clipping, NearPlaneCutsWithCorrectVaryings) {
    // Vertex a is behind the near plane (z < -w); b and c are inside.
    const auto a = clipVertex({0.0, 0.0, -3.0, 1.0}, 10.0);
    const auto b = clipVertex({1.0, 0.0, 1.0, 1.0}, 20.0);
    const auto c = clipVertex({0.0, 1.0, 1.0, 1.0}, 30.0);
    EXPECT_FALSE(insideClipVolume(a, b, c, 4.0));
    const ClippedPolygon<double> polygon = clipTriangle(a, b, c, 1, 4.0);
    ASSERT_EQ(polygon.count, 4);
    for (int i = 0; i < polygon.count; ++i) {
        const ClipVertex<double>& v = polygon.vertices[i];
        EXPECT_GE(v.positionClip.z + v.positionClip.w, -1e-12);
    }
    // On edge a-b the plane z = -w is crossed at t = 0.5 (distances -2 and 2): varying 15.
    bool found = false;
    for (int i = 0; i < polygon.count; ++i) {
        const ClipVertex<double>& v = polygon.vertices[i];
        if (std::abs(v.positionClip.x - 0.5) < 1e-12 && std::abs(v.positionClip.y) < 1e-12) {
            EXPECT_NEAR(v.positionClip.z, -1.0, 1e-12);
            EXPECT_NEAR(v.varyings[0], 15.0, 1e-12);
            found = true;
        }
    }
    EXPECT_TRUE(found);
}

TEST(Clipping, TriangleBehindTheEyeDisappears) {
    const auto a = clipVertex({0.0, 0.0, 2.0, -1.0}, 0.0);
    const auto b = clipVertex({1.0, 0.0, 2.0, -1.0}, 0.0);
    const auto c = clipVertex({0.0, 1.0, 2.0, -1.0}, 0.0);
    EXPECT_EQ(clipTriangle(a, b, c, 1, 4.0).count, 0);
    // Through the pipeline: a triangle crossing the near plane draws without artefacts.
    Frame frame = ndcFrame(16, 16);
    const std::vector<vec3> crossing = {
        {-0.8f, -0.8f, -2.0f}, {0.8f, -0.8f, 0.5f}, {0.0f, 0.8f, 0.5f}};
    EXPECT_GT(coveredPixels(renderReference(triangleScene(crossing), frame)), 10);
}

TEST(Interpolation, PlanesReproduceTheVertexValues) {
    // Vertices on pixel centres: pixel (i, j) is centred at (i + 0.5, j + 0.5).
    const dvec3 p0(1.5, 2.5, 0.0), p1(7.5, 3.5, 0.0), p2(2.5, 9.5, 0.0);
    const PlaneSetup<double> setup(p0, p1, p2);
    const Plane<double> plane = setup.plane(1.0, 4.0, -2.0);
    EXPECT_NEAR(plane.at(1, 2), 1.0, 1e-12);
    EXPECT_NEAR(plane.at(7, 3), 4.0, 1e-12);
    EXPECT_NEAR(plane.at(2, 9), -2.0, 1e-12);
}

TEST(Interpolation, PerspectiveCorrectDiffersFromScreenSpace) {
    // A Gouraud triangle with very different depths: the colour in its screen-space middle is
    // pulled towards the near vertex only when interpolation is perspective-correct.
    Scene scene;
    Mesh mesh;
    mesh.positions = {{-1.0f, -1.0f, -1.0f}, {1.0f, -1.0f, -1.0f}, {0.0f, 1.0f, -8.0f}};
    mesh.normals = {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}};
    mesh.colors = {vec4(1.0f), vec4(1.0f), vec4(0.0f, 0.0f, 0.0f, 1.0f)};
    mesh.indices = {0, 1, 2};
    scene.meshes.push_back(mesh);
    scene.instances.push_back({});
    Frame frame = ndcFrame(32, 32);
    frame.mode = ShadingMode::Gouraud;
    frame.clipFromEye = glm::perspective(glm::radians(90.0), 1.0, 0.5, 20.0);
    const Image perspective = renderReference(scene, frame);
    frame.interpolation = Interpolation::Screen;
    const Image screen = renderReference(scene, frame);
    // Somewhere inside, perspective-correct is brighter (nearer the white vertices).
    int brighter = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            if (perspective.at(x, y).a && perspective.at(x, y).r > screen.at(x, y).r + 10)
                ++brighter;
    EXPECT_GT(brighter, 10);
}

TEST(ColorOutput, UnormRoundsHalfToEvenInThePipelinePrecision) {
    EXPECT_EQ(toUnorm8(0.5f), 128); // 127.5 -> 128 (even)
    EXPECT_EQ(toUnorm8(0.5), 128);
    EXPECT_EQ(toUnorm8(0.1f), 26); // fl(0.1f * 255) = 25.5 -> 26
    EXPECT_EQ(toUnorm8(-0.2f), 0);
    EXPECT_EQ(toUnorm8(1.7f), 255);
    int ties = 0;
    for (int k = 0; k < 255; ++k) {
        const float x = (static_cast<float>(k) + 0.5f) / 255.0f;
        if (x * 255.0f != static_cast<float>(k) + 0.5f) continue;
        ++ties;
        EXPECT_EQ(toUnorm8(x), k % 2 == 0 ? k : k + 1) << k; // llvmpipe, measured
    }
    EXPECT_GT(ties, 100);
    EXPECT_EQ(toDepth24(1.0), 16777215u);
    EXPECT_EQ(toDepth24(0.5), 8388608u);
}

Image imageOf(int width, int height, const std::vector<std::uint8_t>& gray) {
    Image image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t g = gray[static_cast<std::size_t>(y) * width + x];
            image.set(x, y, {g, g, g, 255});
        }
    return image;
}

TEST(TextureSampling, MipChainIsTheBoxFilterRoundedToUnorm8) {
    const Image image = imageOf(4, 4, {0, 1, 10, 20, 2, 3, 30, 41, 100, 100, 7, 7, 100, 100, 7, 8});
    const std::vector<MipLevel> levels = buildMipChain(image);
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(levels[1].width, 2);
    EXPECT_EQ(levels[1].at(0, 0).r, 2);  // (0+1+2+3)/4 = 1.5 -> 2
    EXPECT_EQ(levels[1].at(1, 0).r, 25); // 101/4 = 25.25
    EXPECT_EQ(levels[1].at(0, 1).r, 100);
    EXPECT_EQ(levels[1].at(1, 1).r, 7); // 29/4 = 7.25
    EXPECT_EQ(levels[2].width, 1);
    // NPOT: each level is floor(size / 2), down to 1 x 1.
    const std::vector<MipLevel> npot = buildMipChain(Image(5, 3));
    ASSERT_EQ(npot.size(), 3u);
    EXPECT_EQ(npot[1].width, 2);
    EXPECT_EQ(npot[1].height, 1);
    EXPECT_EQ(npot[2].width, 1);
}

TEST(TextureSampling, WrapModes) {
    EXPECT_EQ(wrapTexel(-1, 4, kRepeat), 3);
    EXPECT_EQ(wrapTexel(4, 4, kRepeat), 0);
    EXPECT_EQ(wrapTexel(-5, 4, kRepeat), 3);
    EXPECT_EQ(wrapTexel(-1, 4, kClampToEdge), 0);
    EXPECT_EQ(wrapTexel(9, 4, kClampToEdge), 3);
    EXPECT_EQ(wrapTexel(-1, 4, kMirroredRepeat), 0);
    EXPECT_EQ(wrapTexel(-2, 4, kMirroredRepeat), 1);
    EXPECT_EQ(wrapTexel(4, 4, kMirroredRepeat), 3);
    EXPECT_EQ(wrapTexel(5, 4, kMirroredRepeat), 2);
    EXPECT_EQ(wrapTexel(8, 4, kMirroredRepeat), 0);
}

TEST(TextureSampling, FiltersAndLevelOfDetail) {
    Sampler sampler;
    sampler.magFilter = 0x2600; // NEAREST
    sampler.minFilter = 0x2700; // NEAREST_MIPMAP_NEAREST
    const TextureSampler nearest(imageOf(2, 2, {0, 255, 255, 0}), sampler);
    EXPECT_EQ(nearest.sample(0.25, 0.25, -1.0).r, 0.0);                   // texel (0, 0)
    EXPECT_EQ(nearest.sample(0.75, 0.25, -1.0).r, 1.0);                   // texel (1, 0)
    EXPECT_NEAR(nearest.sample(0.25, 0.25, 1.0).r, 128.0 / 255.0, 1e-12); // level 1
    sampler.magFilter = 0x2601;                                           // LINEAR
    const TextureSampler linear(imageOf(2, 2, {0, 255, 255, 0}), sampler);
    EXPECT_NEAR(linear.sample(0.5, 0.25, -1.0).r, 0.5, 1e-12);
    // One texel per pixel: lambda 0; two: 1.
    EXPECT_NEAR(linear.levelOfDetail(0.5, 0.0, 0.0, 0.5), 0.0, 1e-12);
    EXPECT_NEAR(linear.levelOfDetail(1.0, 0.0, 0.0, 1.0), 1.0, 1e-12);
    // Between powers of two llvmpipe's log2 is linear in the mantissa: rho^2 = 3 gives
    // 0.5 * (1 + 0.5) = 0.75, not 0.5 * log2(3) = 0.79.
    EXPECT_NEAR(linear.levelOfDetail(std::sqrt(3.0) / 2.0, 0.0, 0.0, 0.0), 0.75, 1e-12);
}

// softpipe's rule (LodRule::Softpipe): rho is the largest single derivative in texels, not the
// longer derivative vector, and its log2 is Mesa's table of 8 mantissa bits.
TEST(TextureSampling, SoftpipesLevelOfDetailTakesTheLargestDerivative) {
    Sampler sampler;
    sampler.minFilter = 0x2703; // LINEAR_MIPMAP_LINEAR
    const Image image = imageOf(2, 2, {0, 255, 255, 0});
    const TextureSampler llvmpipe(image, sampler, LodRule::Llvmpipe);
    const TextureSampler softpipe(image, sampler, LodRule::Softpipe);
    // Along one axis the two agree: one texel per pixel, lambda 0; two, 1.
    EXPECT_NEAR(softpipe.levelOfDetail(0.5, 0.0, 0.0, 0.5), 0.0, 1e-6);
    EXPECT_NEAR(softpipe.levelOfDetail(1.0, 0.0, 0.0, 1.0), 1.0, 1e-6);
    // A diagonal step of one texel in u and in v: softpipe's rho is 1 (lambda 0), llvmpipe's
    // rho^2 is 2 (lambda 0.5). The negative control: the rules differ where the issue's
    // textured cases differ.
    EXPECT_NEAR(softpipe.levelOfDetail(0.5, 0.5, 0.0, 0.0), 0.0, 1e-6);
    EXPECT_NEAR(llvmpipe.levelOfDetail(0.5, 0.5, 0.0, 0.0), 0.5, 1e-12);
    // Between powers of two, Mesa's table: log2(3) from 1 + 128/256 = 1.5, 1.58496.
    EXPECT_NEAR(softpipe.levelOfDetail(1.5, 0.0, 0.0, 0.0), std::log2(3.0), 1e-6);
    // 1 + 1/1000 rounds to the table's first entry: exactly 0.
    EXPECT_EQ(softpipe.levelOfDetail(1.001 / 2.0, 0.0, 0.0, 0.0), 0.0);
}

TEST(ColorOutput, MaskDiscardsAndBlendMixesOverOpaque) {
    const Frame frame = ndcFrame(8, 8);
    const std::vector<vec3> full = {
        {-1.0f, -1.0f, -0.5f}, {3.0f, -1.0f, -0.5f}, {-1.0f, 3.0f, -0.5f}};
    Scene scene = triangleScene(full);
    scene.materials.push_back(Material{});
    Material& material = scene.materials[0];
    scene.meshes[0].material = 0;
    material.baseColorFactor = vec4(1.0f, 0.0f, 0.0f, 0.25f);
    material.alphaMode = AlphaMode::Mask; // alpha 0.25 < cutoff 0.5: discarded
    EXPECT_EQ(coveredPixels(renderReference(scene, frame)), 0);
    material.alphaCutoff = 0.25f; // reaches the cutoff: kept, opaque
    EXPECT_EQ(renderReference(scene, frame).at(3, 3), (Rgba8{255, 0, 0, 255}));
    // Blend over an opaque white triangle behind it, later in the scene but drawn first; the
    // blended one is nearer (at equal depth GL_LESS would reject it).
    material.alphaMode = AlphaMode::Blend;
    Mesh white = scene.meshes[0];
    white.material = -1;
    for (vec3& p : scene.meshes[0].positions)
        p.z = -0.6f;
    scene.meshes.push_back(white);
    scene.instances.push_back({1, dmat4(1.0)});
    const Rgba8 mixed = renderReference(scene, frame).at(3, 3);
    // rgb: 0.25 * src + 0.75 * white; alpha: 0.25 + 1 * 0.75.
    EXPECT_EQ(mixed, (Rgba8{255, 191, 191, 255}));
}

TEST(Determinism, SameBytesWhateverTheThreadCount) {
    Scene scene;
    scene.meshes.push_back(procedural::uvSphere(64, 32));
    scene.instances.push_back({});
    RenderSettings settings;
    settings.width = 200;
    settings.height = 150;
    for (ShadingMode mode : kAllShadingModes) {
        settings.mode = mode;
        const Frame frame = resolveFrame(scene, settings);
        for (RefPrecision precision : {RefPrecision::Double, RefPrecision::Float}) {
            const Image one = renderReference(scene, frame, {precision, 1});
            EXPECT_EQ(one, renderReference(scene, frame, {precision, 2}));
            EXPECT_EQ(one, renderReference(scene, frame, {precision, 3}));
        }
    }
}

} // namespace
} // namespace shadelab::ref
