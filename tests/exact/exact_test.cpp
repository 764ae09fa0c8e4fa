// The exact backend (app/exact/): ray-cast analytic surfaces, supersampled. Its pixels are
// checked against the lighting equation written out here with concrete numbers (not through
// phongLightWeighting), against geometry (silhouette areas), against itself (convergence,
// thread count) and against the CPU reference on fine and coarse tessellations.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "exact/exact_renderer.h"
#include "exact/surfaces.h"
#include "exact/teapot_intersector.h"
#include "ref/reference_renderer.h"
#include "scene/procedural.h"
#include "scene/procedural_scene.h"

namespace shadelab {
namespace {

using exact::ExactOptions;
using exact::renderExact;
using exact::renderExactDetailed;

// Values exactly representable in float, so the Frame's floats carry them unchanged.
constexpr double kAmbient = 0.125, kDiffuse = 0.75, kSpecular = 0.5, kShininess = 32.0;

// A camera at `eye` looking at `target`, one point light at lightEye (eye space), the
// background transparent black.
Frame lookAtFrame(int width, int height, dvec3 eye, dvec3 target, dvec3 up, double fovYDegrees,
                  vec3 lightEye, double znear = 0.5, double zfar = 50.0) {
    Frame frame;
    frame.width = width;
    frame.height = height;
    frame.eyeFromWorld = glm::lookAt(eye, target, up);
    frame.znear = znear;
    frame.zfar = zfar;
    frame.clipFromEye = glm::perspective(glm::radians(fovYDegrees),
                                         static_cast<double>(width) / height, znear, zfar);
    frame.ambient = vec3(static_cast<float>(kAmbient));
    LightEye light;
    light.position = vec4(lightEye, 1.0f);
    light.diffuse = vec3(static_cast<float>(kDiffuse));
    light.specular = vec3(static_cast<float>(kSpecular));
    frame.lights = {light};
    frame.shininess = static_cast<float>(kShininess);
    frame.background = vec4(0.0f);
    return frame;
}

ExactOptions samples(int perAxis, int threads = 0) {
    ExactOptions options;
    options.samplesPerAxis = perAxis;
    options.threads = threads;
    return options;
}

// The 8-bit value of a colour channel: clamp, then round to nearest.
int unorm8(double value) {
    return static_cast<int>(std::nearbyint(std::clamp(value, 0.0, 1.0) * 255.0));
}

void expectPixel(const Image& image, int x, int y, dvec3 expected, int alpha = 255) {
    const Rgba8 p = image.at(x, y);
    EXPECT_EQ(p.r, unorm8(expected.r)) << "pixel (" << x << ", " << y << ") red";
    EXPECT_EQ(p.g, unorm8(expected.g)) << "pixel (" << x << ", " << y << ") green";
    EXPECT_EQ(p.b, unorm8(expected.b)) << "pixel (" << x << ", " << y << ") blue";
    EXPECT_EQ(p.a, alpha) << "pixel (" << x << ", " << y << ") alpha";
}

// RMSE over every channel of every pixel, in 8-bit steps.
double rmse(const Image& a, const Image& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.byteCount(); ++i) {
        const double d = static_cast<double>(a.data()[i]) - static_cast<double>(b.data()[i]);
        sum += d * d;
    }
    return std::sqrt(sum / static_cast<double>(a.byteCount()));
}

int maxChannelDifference(Rgba8 a, Rgba8 b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

Frame framedFrame(const Scene& scene, int width, int height) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.mode = ShadingMode::Phong;
    settings.background = vec4(0.0f);
    return resolveFrame(scene, settings);
}

// --- hand-computed pixels ------------------------------------------------------------------

TEST(ExactPixels, SphereHeadOnMatchesTheLightingEquation) {
    // The unit sphere seen from (0, 0, 5): an odd-sized image's centre ray is the -Z axis and
    // hits the sphere at (0, 0, 1), eye space (0, 0, -4), normal (0, 0, 1).
    const Scene scene = proceduralScene("sphere:16");
    const Frame frame = lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0});
    const Image image = renderExact(scene, frame, samples(1));

    // L = normalize((2, 2, 0) - (0, 0, -4)) = (2, 2, 4) / sqrt(24); N.L = 4 / sqrt(24).
    // R = 2 (N.L) N - L = (-2, -2, 4) / sqrt(24); V = (0, 0, 1); R.V = 4 / sqrt(24).
    const double nDotL = 4.0 / std::sqrt(24.0), rDotV = 4.0 / std::sqrt(24.0);
    const double weighting = kAmbient + kDiffuse * nDotL + kSpecular * std::pow(rDotV, kShininess);
    const dvec3 base(0.9f, 0.45f, 0.2f); // the sphere's baseColorFactor (procedural_scene.cpp)
    expectPixel(image, 10, 10, weighting * base);
    // The corners see the background.
    EXPECT_EQ(image.at(0, 0), (Rgba8{0, 0, 0, 0}));
}

TEST(ExactPixels, SphereUnderAnInstanceTransform) {
    // The sphere scaled by 2 and moved to (0, 0, -3): hit at (0, 0, -1), eye space (0, 0, -6).
    // A mirroring transform (x -> -x) on top must change nothing: the normals still point out.
    Scene scene = proceduralScene("sphere:16");
    scene.instances[0].worldFromModel =
        glm::translate(dmat4(1.0), dvec3(0, 0, -3)) * glm::scale(dmat4(1.0), dvec3(-2.0, 2.0, 2.0));
    const Frame frame = lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {0, 6, -6});
    const Image image = renderExact(scene, frame, samples(1));
    // L = normalize((0, 6, -6) - (0, 0, -6)) = (0, 1, 0): N.L = 0; R = -L + 0 = (0, -1, 0),
    // R.V = 0: ambient only.
    const dvec3 base(0.9f, 0.45f, 0.2f);
    expectPixel(image, 10, 10, kAmbient * base);

    // The same sphere without the mirror gives the same bytes at 2x2 samples.
    Scene unmirrored = scene;
    unmirrored.instances[0].worldFromModel =
        glm::translate(dmat4(1.0), dvec3(0, 0, -3)) * glm::scale(dmat4(1.0), dvec3(2.0));
    const Frame lit = lookAtFrame(41, 31, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40.0, {-3, 3, 0});
    EXPECT_EQ(renderExact(scene, lit, samples(2)), renderExact(unmirrored, lit, samples(2)));
}

TEST(ExactPixels, TorusPixelMatchesTheLightingEquation) {
    // The torus (R = 1, r = 0.35, around Y) seen from (1, 0, 5) down -Z: the centre ray
    // x = 1, y = 0 meets the outer surface where sqrt(1 + z^2) = 1.35, z = sqrt(1.35^2 - 1).
    const Scene scene = proceduralScene("torus:32");
    const Frame frame = lookAtFrame(21, 21, {1, 0, 5}, {1, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0});
    const Image image = renderExact(scene, frame, samples(1));

    const double z = std::sqrt(1.35 * 1.35 - 1.0);    // 0.906918...
    const dvec3 positionEye(0.0, 0.0, z - 5.0);       // the eye sits at (1, 0, 5)
    const dvec3 normalEye(1.0 / 1.35, 0.0, z / 1.35); // away from the tube's centre (1, 0, 0)
    const dvec3 toLight = dvec3(2, 2, 0) - positionEye;
    const dvec3 l = toLight / std::sqrt(glm::dot(toLight, toLight));
    const double nDotL = glm::dot(normalEye, l);
    const dvec3 r = 2.0 * nDotL * normalEye - l;
    const dvec3 v = -positionEye / std::sqrt(glm::dot(positionEye, positionEye));
    const double weighting = kAmbient + kDiffuse * std::max(nDotL, 0.0) +
                             kSpecular * std::pow(std::max(glm::dot(r, v), 0.0), kShininess);
    const dvec3 base(0.4f, 0.8f, 0.4f);
    expectPixel(image, 10, 10, weighting * base);

    // From (0, 5, 0) straight down the centre ray goes through the hole.
    const Frame throughHole =
        lookAtFrame(21, 21, {0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 30.0, {2, 2, 0});
    EXPECT_EQ(renderExact(scene, throughHole, samples(1)).at(10, 10), (Rgba8{0, 0, 0, 0}));
}

TEST(ExactPixels, TexturedPlanePixelsMatchTheCheckerboard) {
    // Looking straight down at the plane (half extent 2) from 5 above (x, z), image up = -Z,
    // so eye space is world shifted: N_eye = (0, 0, 1), P_eye = (0, 0, -5). plane() maps
    // x = (2u - 1) 2, z = (2v - 1) 2, and the 256 x 256 checkerboard has 32-texel squares.
    const Scene scene = proceduralScene("plane:4");
    const Image& checker = scene.images[0];
    const Rgba8 light{235, 230, 215, 255}, dark{40, 80, 150, 255};
    ASSERT_EQ(checker.at(0, 0), light);
    ASSERT_EQ(checker.at(32, 0), dark);

    // L = normalize((1, 2, 0) - (0, 0, -5)) = (1, 2, 5) / sqrt(30), N = V = (0, 0, 1).
    const dvec3 normal(0, 0, 1), view(0, 0, 1), l = dvec3(1, 2, 5) / std::sqrt(30.0);
    const double nDotL = glm::dot(normal, l);
    const double rDotV = glm::dot(2.0 * nDotL * normal - l, view);
    const double weighting =
        kAmbient + kDiffuse * nDotL + kSpecular * std::pow(std::max(rDotV, 0.0), kShininess);
    const auto rgb = [](Rgba8 c) { return dvec3(c.r, c.g, c.b) / 255.0; };

    const auto centrePixel = [&](double u, double v) {
        const dvec3 above((2.0 * u - 1.0) * 2.0, 5.0, (2.0 * v - 1.0) * 2.0);
        const Frame frame =
            lookAtFrame(21, 21, above, above - dvec3(0, 5, 0), {0, 0, -1}, 20.0, {1, 2, 0});
        return renderExact(scene, frame, samples(1));
    };
    // u = 16 / 256, v = 48 / 256: between texel centres 15.5, 16.5 and 47.5, 48.5, all four in
    // square (0, 1), which is dark.
    expectPixel(centrePixel(16.0 / 256, 48.0 / 256), 10, 10, weighting * rgb(dark));
    // u = 32.25 / 256: 3/4 of the way from texel 31 (dark, square 0) to 32 (light, square 1)
    // in row 48 (square row 1): bilinear gives 0.25 dark + 0.75 light.
    expectPixel(centrePixel(32.25 / 256, 48.0 / 256), 10, 10,
                weighting * (0.25 * rgb(dark) + 0.75 * rgb(light)));
}

TEST(ExactPixels, SpecularAndCoverageOutputs) {
    // The light at the eye: at the head-on point R = V, so the specular weighting is exactly
    // the light's specular colour (R.V = 1), luminance 0.5.
    const Scene scene = proceduralScene("sphere:16");
    const Frame frame = lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {0, 0, 0});
    const exact::ExactResult result = renderExactDetailed(scene, frame, samples(1));
    ASSERT_EQ(result.coverage.size(), 21u * 21u);
    ASSERT_EQ(result.specular.size(), 21u * 21u);
    const std::size_t centre = 10 * 21 + 10;
    EXPECT_FLOAT_EQ(result.specular[centre], static_cast<float>(kSpecular));
    EXPECT_EQ(result.coverage[centre], 1.0f);
    EXPECT_EQ(result.coverage[0], 0.0f);
    EXPECT_EQ(result.specular[0], 0.0f);
    // Away from the centre R.V < 1.
    EXPECT_LT(result.specular[centre + 2], result.specular[centre]);

    // With 4 x 4 samples and a transparent background, alpha is the coverage.
    const exact::ExactResult fine = renderExactDetailed(scene, frame, samples(4));
    int partial = 0;
    for (int y = 0; y < 21; ++y)
        for (int x = 0; x < 21; ++x) {
            const float coverage = fine.coverage[static_cast<std::size_t>(y * 21 + x)];
            EXPECT_EQ(fine.color.at(x, y).a, unorm8(coverage)) << x << ", " << y;
            if (coverage > 0.0f && coverage < 1.0f) ++partial;
        }
    EXPECT_GT(partial, 20); // the silhouette crosses pixels
}

TEST(ExactPixels, SamplesAreClampedBeforeTheyAreAveraged) {
    // Ambient 8 saturates every lit sample (8 x 0.2 > 1 in the bluest channel), so a pixel is
    // coverage x 1 + (1 - coverage) x 0: as the colour buffer clamps each sample's colour.
    // Averaging first and clamping after would saturate partly covered pixels as well.
    const Scene scene = proceduralScene("sphere:16");
    Frame frame = lookAtFrame(31, 31, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0});
    frame.ambient = vec3(8.0f);
    const exact::ExactResult result = renderExactDetailed(scene, frame, samples(4));
    int partial = 0;
    for (int y = 0; y < 31; ++y)
        for (int x = 0; x < 31; ++x) {
            const float coverage = result.coverage[static_cast<std::size_t>(y * 31 + x)];
            const int expected = unorm8(coverage);
            const Rgba8 p = result.color.at(x, y);
            EXPECT_EQ(p.r, expected) << x << ", " << y;
            EXPECT_EQ(p.b, expected) << x << ", " << y;
            partial += coverage > 0.0f && coverage < 1.0f ? 1 : 0;
        }
    EXPECT_GT(partial, 20);
}

TEST(ExactPixels, AlphaModesFollowSurfaceGlsl) {
    // Head-on sphere pixel, one sample, light at the eye so N.L = R.V = 1:
    // weighting = ambient + diffuse + specular.
    Scene scene = proceduralScene("sphere:16");
    const Frame frame = lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {0, 0, 0});
    const dvec3 lit = (kAmbient + kDiffuse + kSpecular) * dvec3(0.9f, 0.45f, 0.2f);
    Material& material = scene.materials[0];

    // Blended over the transparent black background, after GL clamps the fragment's colour
    // (lit.r = 1.2375).
    material.alphaMode = AlphaMode::Blend;
    material.baseColorFactor.a = 0.5f;
    expectPixel(renderExact(scene, frame, samples(1)), 10, 10, 0.5 * glm::min(lit, dvec3(1.0)),
                unorm8(0.5));

    material.alphaMode = AlphaMode::Mask; // 0.5 reaches the cutoff: kept, opaque
    expectPixel(renderExact(scene, frame, samples(1)), 10, 10, lit, 255);

    material.baseColorFactor.a = 0.25f; // below it: discarded, the back face is culled
    EXPECT_EQ(renderExact(scene, frame, samples(1)).at(10, 10), (Rgba8{0, 0, 0, 0}));

    material.alphaMode = AlphaMode::Opaque; // alpha ignored
    expectPixel(renderExact(scene, frame, samples(1)), 10, 10, lit, 255);
}

TEST(ExactPixels, VertexColoursTintAsSurfaceGlslMultipliesThem) {
    // COLOR_0 the same at every vertex (a tint) multiplies the texel colour, as
    // shading/surface.h (and surface.glsl) has it: the head-on pixel of AlphaModes, tinted.
    Scene scene = proceduralScene("sphere:16");
    const Frame frame = lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {0, 0, 0});
    const dvec3 lit = (kAmbient + kDiffuse + kSpecular) * dvec3(0.9f, 0.45f, 0.2f);
    const vec4 tint(0.5f, 1.0f, 0.25f, 1.0f);
    Mesh& mesh = scene.meshes[0];
    mesh.colors.assign(mesh.positions.size(), tint);
    expectPixel(renderExact(scene, frame, samples(1)), 10, 10, lit * dvec3(vec3(tint)), 255);
    // A colour that varies between vertices has no exact value on the true surface: refused.
    mesh.colors[3] = vec4(1.0f);
    try {
        exact::requireAnalyticSurfaces(scene);
        ADD_FAILURE() << "a varying COLOR_0 was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("COLOR_0 that varies from vertex to vertex"),
                  std::string::npos)
            << e.what();
    }
}

// --- geometry ------------------------------------------------------------------------------

TEST(ExactGeometry, SphereSilhouetteAreaMatchesItsProjection) {
    // The unit sphere at distance 5 subtends asin(1/5); its silhouette is a circle of radius
    // tan(asin(0.2)) / tan(fov / 2) in NDC, so pi (radius * 32)^2 pixels in a 64 x 64 image.
    const Scene scene = proceduralScene("sphere:16");
    const Frame frame = lookAtFrame(64, 64, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0});
    // 24.43
    const double radiusPixels = std::tan(std::asin(0.2)) / std::tan(glm::radians(15.0)) * 32.0;
    const double expected = std::numbers::pi * radiusPixels * radiusPixels;
    for (const int n : {4, 8}) {
        const exact::ExactResult result = renderExactDetailed(scene, frame, samples(n));
        double area = 0.0;
        for (const float c : result.coverage)
            area += static_cast<double>(c);
        std::cout << "[ measured ] " << n << "x" << n << ": silhouette area " << area
                  << " pixels, projection " << expected << "\n";
        // Regular-grid coverage of a circle: the error falls with the sample spacing.
        EXPECT_NEAR(area, expected, expected * (n == 4 ? 2e-3 : 1e-3)) << n << "x" << n;
    }
}

TEST(ExactGeometry, OrthographicSilhouetteAndHeadOnPixel) {
    // glm::ortho with half height 2 on 64 x 64 pixels: the unit sphere's silhouette is a
    // circle of 16 pixels radius, and every ray runs down -Z, so the centre pixel is head-on
    // as in perspective, but with V = (0, 0, 1) everywhere.
    const Scene scene = proceduralScene("sphere:16");
    Frame frame = lookAtFrame(64, 64, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0});
    frame.clipFromEye = glm::ortho(-2.0, 2.0, -2.0, 2.0, frame.znear, frame.zfar);
    const exact::ExactResult result = renderExactDetailed(scene, frame, samples(8));
    double area = 0.0;
    for (const float c : result.coverage)
        area += static_cast<double>(c);
    EXPECT_NEAR(area, std::numbers::pi * 16.0 * 16.0, 0.5);

    // Pixel (32, 32)'s single sample sits at the image centre: hit (0, 0, -4) eye space.
    frame.width = frame.height = 65;
    const Image image = renderExact(scene, frame, samples(1));
    const dvec3 l = dvec3(2, 2, 4) / std::sqrt(24.0);
    const double nDotL = l.z, rDotV = 2.0 * nDotL - l.z; // N = V = (0, 0, 1)
    const double weighting = kAmbient + kDiffuse * nDotL + kSpecular * std::pow(rDotV, kShininess);
    expectPixel(image, 32, 32, weighting * dvec3(0.9f, 0.45f, 0.2f));
}

TEST(ExactGeometry, NearPlaneClipsTheFrontOfTheSphere) {
    // znear = 4.5 lies inside the sphere (its front at depth 4): the front hit is clipped and
    // the back hit faces away, so the centre shows the background, as GL clips and culls.
    const Scene scene = proceduralScene("sphere:16");
    const Frame clipped =
        lookAtFrame(21, 21, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0, {2, 2, 0}, 4.5, 50.0);
    EXPECT_EQ(renderExact(scene, clipped, samples(1)).at(10, 10), (Rgba8{0, 0, 0, 0}));
    // Double-sided, the inside shows: lit with the outward normal (0, 0, -1) at (0, 0, -6),
    // L = normalize((2, 2, 6)) : N.L < 0, R.V = ...: computed from the equation below.
    Scene twoSided = scene;
    twoSided.materials[0].doubleSided = true;
    const Image inside = renderExact(twoSided, clipped, samples(1));
    const dvec3 l = dvec3(2, 2, 6) / std::sqrt(44.0);
    const dvec3 n(0, 0, -1), v(0, 0, 1);
    const double nDotL = glm::dot(n, l);
    const dvec3 r = 2.0 * nDotL * n - l;
    const double weighting = kAmbient + kDiffuse * std::max(nDotL, 0.0) +
                             kSpecular * std::pow(std::max(glm::dot(r, v), 0.0), kShininess);
    expectPixel(inside, 10, 10, weighting * dvec3(0.9f, 0.45f, 0.2f));
}

// A torus at grazing elevations: a horizontal or vertical line crosses its silhouette at most
// four times, so each row and column of the coverage has at most two runs. A speckle (a lost
// root of the quartic) would split a run.
TEST(ExactGeometry, GrazingTorusHasNoSpeckles) {
    const Scene scene = proceduralScene("torus:32");
    for (const double elevationDegrees : {0.0, 0.3, 2.0, 8.0}) {
        const double e = glm::radians(elevationDegrees);
        const dvec3 eye = 4.0 * dvec3(0.0, std::sin(e), std::cos(e));
        const Frame frame = lookAtFrame(160, 80, eye, {0, 0, 0}, {0, 1, 0}, 40.0, {-2, 2, 0});
        const exact::ExactResult result = renderExactDetailed(scene, frame, samples(1));
        const auto covered = [&](int x, int y) {
            return result.coverage[static_cast<std::size_t>(y * 160 + x)] > 0.0f;
        };
        int coveredPixels = 0;
        for (int y = 0; y < 80; ++y) {
            int runs = 0;
            for (int x = 0; x < 160; ++x) {
                coveredPixels += covered(x, y) ? 1 : 0;
                if (covered(x, y) && (x == 0 || !covered(x - 1, y))) ++runs;
            }
            EXPECT_LE(runs, 2) << "elevation " << elevationDegrees << " row " << y;
        }
        for (int x = 0; x < 160; ++x) {
            int runs = 0;
            for (int y = 0; y < 80; ++y)
                if (covered(x, y) && (y == 0 || !covered(x, y - 1))) ++runs;
            EXPECT_LE(runs, 2) << "elevation " << elevationDegrees << " column " << x;
        }
        EXPECT_GT(coveredPixels, 500) << elevationDegrees;
    }
}

TEST(ExactGeometry, TeapotPatchesAreTheOnesTeapotTessellates) {
    // procedural::teapotPatch() is what teapot() evaluates: same points, same normals.
    constexpr int tessellation = 4, side = tessellation + 1;
    const Mesh pot = procedural::teapot(tessellation);
    ASSERT_EQ(procedural::teapotPatchCount(), 32);
    for (int p = 0; p < procedural::teapotPatchCount(); ++p) {
        const std::array<dvec3, 16> control = procedural::teapotPatch(p);
        for (int i = 0; i < side; ++i)
            for (int j = 0; j < side; ++j) {
                const std::size_t vertex = static_cast<std::size_t>((p * side + i) * side + j);
                const double u = static_cast<double>(i) / tessellation;
                const double v = static_cast<double>(j) / tessellation;
                const dvec3 position = procedural::evaluateBezierPatch(control, u, v).position;
                EXPECT_LT(glm::length(position - dvec3(pot.positions[vertex])), 1e-6) << p;
                const dvec3 normal = procedural::bezierPatchNormal(control, u, v);
                EXPECT_LT(glm::length(normal - dvec3(pot.normals[vertex])), 1e-6) << p;
            }
    }
}

// The nearest crossing from outside by brute force: Newton's method on (u, v, t) from a
// 33 x 33 grid of seeds on every patch near the ray (the seeds within 0.3 of it), independent
// of the cells, boxes and splits of TeapotIntersector. -1 when there is none.
double bruteForceNearestFront(const exact::RayModel& ray) {
    double nearest = -1.0;
    for (int p = 0; p < procedural::teapotPatchCount(); ++p) {
        const std::array<dvec3, 16> control = procedural::teapotPatch(p);
        // Skip a patch whose control points all lie more than 0.3 from the ray on one side.
        bool near = false;
        for (const dvec3& point : control)
            near = near ||
                   glm::length(point - (ray.origin + glm::dot(point - ray.origin, ray.direction) *
                                                         ray.direction)) < 1.5;
        if (!near) continue;
        for (int i = 0; i <= 32; ++i)
            for (int j = 0; j <= 32; ++j) {
                double u = i / 32.0, v = j / 32.0;
                procedural::BezierPatchPoint point = procedural::evaluateBezierPatch(control, u, v);
                double t = glm::dot(point.position - ray.origin, ray.direction);
                if (glm::length(point.position - (ray.origin + t * ray.direction)) > 0.3) continue;
                bool converged = false;
                for (int iteration = 0; iteration < 40 && !converged; ++iteration) {
                    // [dP/du dP/dv -d] (du, dv, dt) = -(P - o - t d).
                    const dvec3 residual = point.position - (ray.origin + t * ray.direction);
                    const dmat3 jacobian(point.dPdu, point.dPdv, -ray.direction);
                    if (glm::determinant(jacobian) == 0.0) break;
                    const dvec3 step = glm::inverse(jacobian) * -residual;
                    u += step.x;
                    v += step.y;
                    t += step.z;
                    if (u < -0.5 || u > 1.5 || v < -0.5 || v > 1.5) break;
                    point = procedural::evaluateBezierPatch(control, u, v);
                    converged =
                        std::abs(step.x) + std::abs(step.y) < 1e-13 &&
                        glm::length(point.position - (ray.origin + t * ray.direction)) < 1e-10;
                }
                if (!converged || u < -1e-9 || u > 1 + 1e-9 || v < -1e-9 || v > 1 + 1e-9) continue;
                const dvec3 normal = procedural::bezierPatchNormal(control, std::clamp(u, 0.0, 1.0),
                                                                   std::clamp(v, 0.0, 1.0));
                if (glm::dot(normal, ray.direction) < 0.0 && t > 0.0 &&
                    (nearest < 0.0 || t < nearest))
                    nearest = t;
            }
    }
    return nearest;
}

TEST(ExactGeometry, TeapotFindsTheNearestCrossingAtTheSilhouettes) {
    // Rays through the pixels the silhouette crosses, where roots come in close pairs and
    // Newton from a cell's centre alone loses some (measured: 2 of 10800 rays over the whole
    // image without the cell splits).
    const Scene scene = proceduralScene("teapot:4");
    const exact::TeapotIntersector& teapot = exact::TeapotIntersector::shared();
    int rays = 0, wrong = 0;
    for (const dvec3 direction :
         {dvec3(0.35, 0.45, 1.0), dvec3(-1.0, 0.1, 0.2), dvec3(1.0, -0.3, -0.5)}) {
        RenderSettings settings;
        settings.width = 64;
        settings.height = 48;
        settings.target = dvec3(0.0, 1.5, 0.0);
        settings.eye = *settings.target + 8.0 * glm::normalize(direction);
        const Frame frame = resolveFrame(scene, settings);
        const exact::ExactResult coverage = renderExactDetailed(scene, frame, samples(2));
        const dmat4 eyeFromClip = glm::inverse(frame.clipFromEye);
        const dmat4 modelFromEye =
            glm::inverse(instanceMatrices(frame, scene.instances[0]).eyeFromModel);
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) {
                const float c = coverage.coverage[static_cast<std::size_t>(y * 64 + x)];
                if (!(c > 0.0f && c < 1.0f)) continue;
                for (int k = 0; k < 9; ++k) {
                    const double xNdc = 2.0 * (x + (k % 3 + 0.5) / 3.0) / 64 - 1.0;
                    const double yNdc = 2.0 * (47 - y + (k / 3 + 0.5) / 3.0) / 48 - 1.0;
                    const dvec4 nearH = eyeFromClip * dvec4(xNdc, yNdc, -1.0, 1.0);
                    const dvec4 farH = eyeFromClip * dvec4(xNdc, yNdc, 0.0, 1.0);
                    const dvec3 originModel = dvec3(modelFromEye * (nearH / nearH.w));
                    const dvec3 towards = dvec3(modelFromEye * (farH / farH.w));
                    const exact::RayModel ray{originModel, glm::normalize(towards - originModel)};
                    exact::HitList hits;
                    teapot.intersect(ray, 0.0, 1e9, hits, true);
                    double nearest = -1.0;
                    for (int h = 0; h < hits.size() && nearest < 0.0; ++h)
                        if (glm::dot(hits[h].normalModel, ray.direction) < 0.0) nearest = hits[h].t;
                    const double expected = bruteForceNearestFront(ray);
                    ++rays;
                    if (std::abs(nearest - expected) > 1e-7) ++wrong;
                }
            }
    }
    std::cout << "[ measured ] silhouette rays " << rays << ", nearest front crossing wrong "
              << wrong << "\n";
    EXPECT_GT(rays, 1500);
    EXPECT_EQ(wrong, 0);
}

TEST(ExactGeometry, PolynomialRootsAreFoundNearDoubleRoots) {
    std::array<double, 4> roots{};
    // (x - 1)(x - 2)(x - 3)(x - 4) = x^4 - 10 x^3 + 35 x^2 - 50 x + 24.
    ASSERT_EQ(exact::polynomialRoots({24, -50, 35, -10, 1}, 4, -10, 10, roots), 4);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(roots[static_cast<std::size_t>(i)], i + 1.0, 1e-14);
    // Two roots 2e-6 apart (a ray that just grazes): (x^2 - 1e-12)(x^2 + 1).
    ASSERT_EQ(exact::polynomialRoots({-1e-12, 0, 1 - 1e-12, 0, 1}, 4, -10, 10, roots), 2);
    EXPECT_NEAR(roots[0], -1e-6, 1e-18);
    EXPECT_NEAR(roots[1], 1e-6, 1e-18);
    // Just missing: (x^2 + 1e-12)(x^2 + 1) has none.
    EXPECT_EQ(exact::polynomialRoots({1e-12, 0, 1 + 1e-12, 0, 1}, 4, -10, 10, roots), 0);
    // Only those inside the interval.
    ASSERT_EQ(exact::polynomialRoots({24, -50, 35, -10, 1}, 4, 1.5, 3.5, roots), 2);
    EXPECT_NEAR(roots[0], 2.0, 1e-14);
}

// --- supersampling -------------------------------------------------------------------------

TEST(ExactSampling, ConvergesAsSamplesIncrease) {
    // The torus has silhouettes at every angle and a highlight; successive sample counts
    // change the image less and less, and each comes closer to the 16 x 16 image.
    const Scene scene = proceduralScene("torus:32");
    const Frame frame = framedFrame(scene, 96, 72);
    const Image reference = renderExact(scene, frame, samples(16));
    std::vector<Image> images;
    for (const int n : {1, 2, 4, 8})
        images.push_back(renderExact(scene, frame, samples(n)));
    double previousStep = 1e9, previousError = 1e9;
    for (std::size_t k = 0; k < images.size(); ++k) {
        const double error = rmse(images[k], reference);
        std::cout << "[ measured ] " << (1 << k) << "x" << (1 << k) << ": RMSE to 16x16 " << error;
        if (k > 0)
            std::cout << ", to " << (1 << (k - 1)) << "x" << (1 << (k - 1)) << " "
                      << rmse(images[k], images[k - 1]);
        std::cout << "\n";
        EXPECT_LT(error, previousError) << "samples level " << k;
        previousError = error;
        if (k == 0) continue;
        const double step = rmse(images[k], images[k - 1]);
        EXPECT_LT(step, previousStep) << "samples level " << k;
        previousStep = step;
    }
    EXPECT_LT(previousError, 1.0); // 8 x 8 is within one 8-bit step of 16 x 16 in RMSE
    EXPECT_GT(rmse(images[0], reference), 2.0 * previousError);
}

TEST(ExactSampling, ImageDoesNotDependOnThreadCount) {
    for (const char* spec : {"teapot:4", "torus:16", "plane:2"}) {
        const Scene scene = proceduralScene(spec);
        const Frame frame = framedFrame(scene, 64, 48);
        const exact::ExactResult one = renderExactDetailed(scene, frame, samples(2, 1));
        const exact::ExactResult three = renderExactDetailed(scene, frame, samples(2, 3));
        EXPECT_EQ(one.color, three.color) << spec;
        EXPECT_EQ(one.coverage, three.coverage) << spec;
        EXPECT_EQ(one.specular, three.specular) << spec;
    }
}

// --- refusals ------------------------------------------------------------------------------

TEST(ExactRefusal, MeshWithoutASurfaceIsNamed) {
    const Scene cube = proceduralScene("cube");
    const Frame frame = framedFrame(cube, 16, 16);
    try {
        exact::requireAnalyticSurfaces(cube);
        FAIL() << "the cube has no analytic surface";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("'cube'"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    EXPECT_THROW(renderExact(cube, frame, samples(1)), Error);

    // One mesh without a surface among others: that one is named.
    Scene mixed = proceduralScene("sphere:8");
    Mesh loaded = procedural::uvSphere(8, 4);
    loaded.name = "fromGltf";
    loaded.surface.reset();
    mixed.meshes.push_back(loaded);
    try {
        exact::requireAnalyticSurfaces(mixed);
        FAIL() << "mesh 'fromGltf' has no analytic surface";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("'fromGltf'"), std::string::npos);
    }
    EXPECT_NO_THROW(exact::requireAnalyticSurfaces(proceduralScene("teapot:2")));
    EXPECT_THROW(renderExact(proceduralScene("sphere:8"), frame, samples(0)), Error);
    EXPECT_THROW(renderExact(proceduralScene("sphere:8"), frame, samples(65)), Error);
}

// --- against the CPU reference -------------------------------------------------------------

struct InteriorAgreement {
    int pixels = 0;         // compared: the pixel and its 8 neighbours covered in both images
    int maxDifference = 0;  // 8-bit steps, any channel
    double withinOne = 0.0; // fraction within one step
};

InteriorAgreement interiorAgreement(const exact::ExactResult& exactImage, const Image& reference) {
    InteriorAgreement agreement;
    const int width = exactImage.color.width(), height = exactImage.color.height();
    int withinOne = 0;
    for (int y = 1; y + 1 < height; ++y)
        for (int x = 1; x + 1 < width; ++x) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior =
                        interior &&
                        exactImage.coverage[static_cast<std::size_t>((y + dy) * width + x + dx)] ==
                            1.0f &&
                        reference.at(x + dx, y + dy).a == 255;
            if (!interior) continue;
            const int d = maxChannelDifference(exactImage.color.at(x, y), reference.at(x, y));
            ++agreement.pixels;
            agreement.maxDifference = std::max(agreement.maxDifference, d);
            withinOne += d <= 1 ? 1 : 0;
        }
    agreement.withinOne =
        agreement.pixels ? static_cast<double>(withinOne) / agreement.pixels : 0.0;
    // Printed for docs/exact.md, which quotes these numbers.
    std::cout << "[ measured ] interior pixels " << agreement.pixels << ", max difference "
              << agreement.maxDifference << ", within one step " << agreement.withinOne << "\n";
    return agreement;
}

TEST(ExactVersusReference, FineSphereAgreesAwayFromTheSilhouette) {
    ref::RefOptions inDouble;
    inDouble.precision = ref::RefPrecision::Double;
    const Scene fine = proceduralScene("sphere:512");
    const Frame frame = framedFrame(fine, 160, 120);
    const Image reference = ref::renderReference(fine, frame, inDouble);
    // One sample at the pixel centre is what the reference shades: only the tessellation
    // (chords, interpolated normals) separates the two.
    const exact::ExactResult centre = renderExactDetailed(fine, frame, samples(1));
    const InteriorAgreement agreement = interiorAgreement(centre, reference);
    EXPECT_GT(agreement.pixels, 5000);
    EXPECT_LE(agreement.maxDifference, 1); // measured 1
    // 4 x 4 samples average the shading over the pixel, which moves the sharp highlight's
    // pixels by a little more.
    const exact::ExactResult truth = renderExactDetailed(fine, frame, samples(4));
    const InteriorAgreement averaged = interiorAgreement(truth, reference);
    EXPECT_LE(averaged.maxDifference, 3); // measured 3
    EXPECT_GE(averaged.withinOne, 0.995); // measured 0.9991

    // Negative control: a coarse sphere's Phong shading (interpolated normals and flat
    // facets) is visibly off the truth.
    const Scene coarse = proceduralScene("sphere:12");
    const InteriorAgreement off =
        interiorAgreement(truth, ref::renderReference(coarse, frame, inDouble));
    EXPECT_GT(off.maxDifference, 4);
    EXPECT_LT(off.withinOne, 0.9);
}

TEST(ExactVersusReference, PlaneTextureLinesUpWithTheTessellatedPlane) {
    // Close above the plane the texture is magnified (no mipmap level below 0 in either), and
    // one sample at each pixel centre is what the reference computes: the checker edges must
    // land on the same pixels.
    ref::RefOptions inDouble;
    const Scene scene = proceduralScene("plane:1");
    const Frame frame = lookAtFrame(96, 96, {-0.3, 1.0, 0.45}, {-0.3, 0.0, 0.45}, {0, 0, -1}, 40.0,
                                    {0.5, 0.5, 0.5});
    const exact::ExactResult truth = renderExactDetailed(scene, frame, samples(1));
    const Image reference = ref::renderReference(scene, frame, inDouble);
    int worst = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x)
            worst = std::max(worst, maxChannelDifference(truth.color.at(x, y), reference.at(x, y)));
    EXPECT_LE(worst, 1);
    // Negative control: the texture shifted by one texel does not line up.
    Scene shifted = scene;
    for (vec2& uv : shifted.meshes[0].texcoords[0])
        uv.x += 1.0f / 256.0f;
    const Image off = ref::renderReference(shifted, frame, inDouble);
    int worstShifted = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x)
            worstShifted =
                std::max(worstShifted, maxChannelDifference(truth.color.at(x, y), off.at(x, y)));
    std::cout << "[ measured ] plane: largest difference " << worst << ", shifted texture "
              << worstShifted << "\n";
    EXPECT_GT(worstShifted, 50);
}

TEST(ExactVersusReference, TeapotAgreesWithAFineTessellation) {
    // One sample per pixel centre on both sides: away from the silhouette, teapot:48's Phong
    // shading is within one step of the patches (the patch intersection found the right
    // surface: a missed root shows as a pixel far off, as it did on the rim's lip).
    ref::RefOptions inDouble;
    const Scene fine = proceduralScene("teapot:48");
    const int width = 240, height = 180;
    const Frame frame = framedFrame(fine, width, height);
    const exact::ExactResult truth = renderExactDetailed(fine, frame, samples(1));
    const Image reference = ref::renderReference(fine, frame, inDouble);
    const InteriorAgreement agreement = interiorAgreement(truth, reference);
    EXPECT_GT(agreement.pixels, 5000);
    EXPECT_LE(agreement.maxDifference, 3); // measured 2
    EXPECT_GE(agreement.withinOne, 0.998); // measured 0.9993
    // Coverage (alpha over the transparent background) differs only where the silhouette
    // passes between the chords and the true surface, and at the tessellation's pinholes
    // (patch seams are not welded).
    int coverageMismatches = 0, covered = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            covered += truth.color.at(x, y).a > 0 ? 1 : 0;
            coverageMismatches +=
                (truth.color.at(x, y).a > 0) != (reference.at(x, y).a > 0) ? 1 : 0;
        }
    std::cout << "[ measured ] teapot coverage mismatches " << coverageMismatches << " of "
              << covered << " covered pixels\n";
    EXPECT_LT(coverageMismatches, covered / 500);

    // Negative control: teapot:2 is far from the patches.
    const InteriorAgreement coarse = interiorAgreement(
        truth, ref::renderReference(proceduralScene("teapot:2"), frame, inDouble));
    EXPECT_GT(coarse.maxDifference, 10);
    EXPECT_LT(coarse.withinOne, 0.8);
}

} // namespace
} // namespace shadelab
