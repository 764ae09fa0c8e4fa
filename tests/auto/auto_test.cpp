// --mode auto (docs/auto.md), held to what it promises by measurements of its own, not by the
// oracle's report: the chosen drawings, drawn on the backend, against a fresh Phong image of the
// same backend, over a matrix of scenes, budgets, sizes, cameras and backends.
//
// The CI subset runs by default; SHADELAB_AUTO_MATRIX=full runs the whole matrix (ctest label
// long, -DSHADELAB_LONG_TESTS=ON).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/bench_matrix.h"
#include "choice/auto_choice.h"
#include "choice/simplified_bound.h"
#include "compare/agreement.h"
#include "compare/image_compare.h"
#include "ref/reference_renderer.h"
#include "render/scene_renderer.h"
#include "scene/gltf_loader.h"
#include "scene/procedural_scene.h"

// The shipped cost model in every test, and in the shadelab runs they start: no calibration
// file of the machine's user (choice/cost_file.h) changes what is decided.
[[maybe_unused]] const bool kNoCalibration = [] {
    unsetenv("SHADELAB_COST_MODEL");
    setenv("XDG_CONFIG_HOME", "/nonexistent/shadelab-auto-tests", 1);
    return true;
}();

namespace shadelab {
namespace {
namespace fs = std::filesystem;

const fs::path kKhronosModels = "/usr/share/assimp/models/glTF2";

render::GpuContexts& contexts() {
    static render::GpuContexts shared;
    return shared;
}

choice::DrawScene drawOn(render::BackendKind backend) {
    return [backend](const Scene& scene, const Frame& frame) {
        return render::makeSceneRenderer(backend, scene, {}, &contexts())->render(frame);
    };
}

// A scene and how it is looked at.
struct AutoScene {
    std::string name;
    std::function<Scene()> make;
    std::function<void(const Scene&, RenderSettings&)> farCamera = [](const Scene&,
                                                                      RenderSettings&) {};
    // Lights the frame as the scene needs (the facet: a directional light).
    std::function<void(Frame&)> light = [](Frame&) {};
};

Scene loadModel(const fs::path& path) { return loadGltf(path.string()).scene; }

const std::vector<AutoScene>& autoScenes() {
    static const std::vector<AutoScene> scenes = [] {
        std::vector<AutoScene> s;
        for (const char* spec : {"sphere:16", "torus:24", "plane:4", "teapot:4", "cube"})
            s.push_back({spec, [spec] { return proceduralScene(spec); }});
        // The bench's facet: the untextured plane seen from 1000 radii, a directional light
        // (bench/bench_matrix.cpp), where flat is exact.
        AutoScene facet{"facet", [] { return bench::benchSceneAt(bench::benchScene("facet"), 1); }};
        facet.farCamera = [](const Scene&, RenderSettings& settings) {
            bench::BenchCell cell;
            cell.scene = bench::benchScene("facet");
            cell.size = {settings.width, settings.height};
            const RenderSettings bench = bench::cellSettings(cell, bench::BenchConfig{});
            settings.eye = bench.eye;
            settings.target = bench.target;
            settings.fovYDegrees = bench.fovYDegrees;
            settings.znear = bench.znear;
            settings.zfar = bench.zfar;
        };
        facet.light = [](Frame& frame) {
            for (LightEye& light : frame.lights)
                light.position = vec4(glm::normalize(vec3(-0.6f, 0.6f, 1.0f)), 0.0f);
        };
        s.push_back(facet);
        s.push_back({"BoxTextured", [] {
                         return loadModel(kKhronosModels / "BoxTextured-glTF/BoxTextured.gltf");
                     }});
        s.push_back({"2CylinderEngine", [] {
                         return loadModel(kKhronosModels /
                                          "2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
                     }});
        return s;
    }();
    return scenes;
}

const AutoScene& autoScene(const std::string& name) {
    for (const AutoScene& s : autoScenes())
        if (s.name == name) return s;
    throw std::runtime_error("no scene " + name);
}

const Scene& sceneOf(const std::string& name) {
    static std::map<std::string, Scene> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, autoScene(name).make()).first;
    return it->second;
}

enum class Camera { Far, Close };

struct AutoCase {
    std::string scene;
    int budget = 2;
    int width = 160, height = 120;
    Camera camera = Camera::Far;
    render::BackendKind backend = render::BackendKind::Egl;
    float shininess = 32.0f;

    std::string name() const {
        std::string n =
            fmt::format("{}_E{}_{}x{}_{}_{}", scene, budget, width, height,
                        camera == Camera::Far ? "far" : "close", render::toString(backend));
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    }
};

// Close: a third of the default distance from the scene's centre, so a triangle of a coarse mesh
// covers thousands of pixels.
void closeCamera(const Scene& scene, RenderSettings& settings) {
    const BoundingSphere bounds = boundingSphere(scene);
    settings.target = bounds.center;
    settings.eye = bounds.center + glm::normalize(dvec3(0.35, 0.45, 1.0)) * (1.25 * bounds.radius);
    settings.znear = 0.01 * bounds.radius;
    settings.zfar = 4.0 * bounds.radius;
}

// The Phong frame of a case, cleared to alpha 0 (coverage is alpha > 0).
Frame phongFrameOf(const AutoCase& c) {
    const Scene& scene = sceneOf(c.scene);
    const AutoScene& s = autoScene(c.scene);
    RenderSettings settings;
    settings.width = c.width;
    settings.height = c.height;
    settings.mode = ShadingMode::Phong;
    settings.shininess = c.shininess;
    settings.background = vec4(0.1f, 0.1f, 0.1f, 0.0f);
    if (c.camera == Camera::Far)
        s.farCamera(scene, settings);
    else
        closeCamera(scene, settings);
    Frame frame = resolveFrame(scene, settings);
    s.light(frame);
    return frame;
}

// What the test measures of an auto image against the Phong image, on its own.
struct Check {
    int largest = 0;                 // over pixels both cover
    std::size_t coverageDiffers = 0; // covered in one image only
    // Phong's interior pixels (all 8 neighbours covered) the auto image leaves empty
    std::size_t cracks = 0;
    std::size_t covered = 0;
};

Check check(const Image& chosen, const Image& phong) {
    Check k;
    const auto covered = [](const Image& image, int x, int y) { return image.at(x, y).a != 0; };
    for (int y = 0; y < phong.height(); ++y)
        for (int x = 0; x < phong.width(); ++x) {
            const bool inChosen = covered(chosen, x, y), inPhong = covered(phong, x, y);
            if (inPhong) ++k.covered;
            if (inChosen && inPhong)
                k.largest = std::max(k.largest, channelDifference(chosen.at(x, y), phong.at(x, y)));
            if (inChosen == inPhong) continue;
            ++k.coverageDiffers;
            if (!inPhong || x == 0 || y == 0 || x + 1 == phong.width() || y + 1 == phong.height())
                continue;
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior && covered(phong, x + dx, y + dy);
            if (interior) ++k.cracks;
        }
    return k;
}

std::size_t allowance(const Image& image) {
    return static_cast<std::size_t>(choice::kCoverageTolerance * image.width() * image.height());
}

struct Outcome {
    choice::AutoDecision decision;
    Scene scene;
    Frame frame;
    Image chosen, phong;
};

enum class Decide { Measure, Predict };

Outcome decideAndDraw(const AutoCase& c, Decide how = Decide::Measure,
                      const choice::PredictOptions& options = {}) {
    const Scene& scene = sceneOf(c.scene);
    const Frame phongFrame = phongFrameOf(c);
    const std::string backend = render::toString(c.backend);
    Outcome o;
    o.decision = how == Decide::Measure
                     ? choice::chooseDrawings(scene, phongFrame, c.budget,
                                              choice::costModelShipped(backend), drawOn(c.backend))
                     : choice::predictDrawings(scene, phongFrame, c.budget,
                                               choice::costModelShipped(backend), options);
    o.frame = phongFrame;
    o.scene = withChoices(scene, o.frame, o.decision.choices());
    o.chosen = drawOn(c.backend)(o.scene, o.frame);
    o.phong = drawOn(c.backend)(scene, phongFrame);
    return o;
}

std::vector<AutoCase> matrix(bool full) {
    std::vector<AutoCase> cases;
    const std::vector<render::BackendKind> backends =
        full ? std::vector{render::BackendKind::Egl, render::BackendKind::Osmesa,
                           render::BackendKind::Cpu}
             : std::vector{render::BackendKind::Egl};
    for (const AutoScene& s : autoScenes())
        for (render::BackendKind backend : backends)
            for (Camera camera : {Camera::Far, Camera::Close})
                for (auto [w, h] : {std::pair{160, 120}, std::pair{640, 480}})
                    for (int budget : {1, 2, 4, 8}) {
                        AutoCase c{s.name, budget, w, h, camera, backend};
                        if (!full) {
                            // The subset: every scene and camera at the small size, budgets 1
                            // and 8 far, 2 and 4 close; the large size at budget 2, far.
                            const bool small = w == 160;
                            const bool picked =
                                small ? (camera == Camera::Far ? budget == 1 || budget == 8
                                                               : budget == 2 || budget == 4)
                                      : budget == 2 && camera == Camera::Far;
                            if (!picked) continue;
                        }
                        cases.push_back(c);
                    }
    if (!full) // the reference as the backend: a few cases
        for (const char* scene : {"sphere:16", "BoxTextured", "2CylinderEngine"})
            cases.push_back({scene, 2, 160, 120, Camera::Close, render::BackendKind::Cpu});
    return cases;
}

// "flat 3*, gouraud 1*, phong 0* -> gouraud" per primitive, for failure messages.
std::string describe(const choice::AutoDecision& d) {
    std::string text;
    for (const choice::PrimitiveDecision& p : d.primitives) {
        text += fmt::format("[{} px:", p.pixels);
        for (const choice::Candidate& c : p.candidates)
            text += fmt::format(" {} {}{}{} {:.4f}ms", c.name(), c.largest,
                                c.bound >= 0.0 ? fmt::format("/{:.2f}", c.bound) : "",
                                c.withinBudget ? "*" : "", c.costMs);
        text += " -> " + p.choice().name() + "] ";
    }
    return text;
}

bool fullMatrix() {
    const char* value = std::getenv("SHADELAB_AUTO_MATRIX");
    return value && std::string(value) == "full";
}

class AutoMatrix : public ::testing::TestWithParam<AutoCase> {};

TEST_P(AutoMatrix, EveryPixelWithinTheBudgetOfPhongWithoutCracks) {
    const AutoCase& c = GetParam();
    const Outcome o = decideAndDraw(c);
    const Check k = check(o.chosen, o.phong);
    const std::string mix = o.decision.primitives.size() <= 4 ? describe(o.decision) : "";
    RecordProperty("largest", k.largest);
    RecordProperty("coverage_differs", static_cast<int>(k.coverageDiffers));
    RecordProperty("cost_ratio",
                   fmt::format("{:.3f}", o.decision.costMs() / o.decision.phongCostMs()));
    EXPECT_LE(k.largest, c.budget) << c.name() << ": " << mix;
    EXPECT_LE(k.coverageDiffers, allowance(o.phong)) << c.name() << ": " << mix;
    EXPECT_EQ(k.cracks, 0u) << c.name() << ": " << mix;
    EXPECT_GT(k.covered, 0u) << c.name() << ": the scene is not in view";
    // The oracle's own report agrees with the independent measurement.
    int reported = 0;
    for (const choice::PrimitiveDecision& p : o.decision.primitives)
        reported = std::max(reported, p.largest);
    EXPECT_EQ(reported, k.largest) << c.name();
    EXPECT_LE(o.decision.costMs(), o.decision.phongCostMs() + 1e-9)
        << c.name() << ": never dearer than Phong";
}

INSTANTIATE_TEST_SUITE_P(Cases, AutoMatrix, ::testing::ValuesIn(matrix(fullMatrix())),
                         [](const ::testing::TestParamInfo<AutoCase>& param) {
                             return param.param.name();
                         });

// The prediction (issue 20): the drawings chosen without drawing, held to the same checks, and
// every primitive's a priori bound at least what is measured (less the one step of rounding).
class PredictedMatrix : public ::testing::TestWithParam<AutoCase> {};

TEST_P(PredictedMatrix, EveryPixelWithinTheBudgetOfPhongWithoutCracks) {
    const AutoCase& c = GetParam();
    const Outcome o = decideAndDraw(c, Decide::Predict);
    const Check k = check(o.chosen, o.phong);
    const std::string mix = o.decision.primitives.size() <= 4 ? describe(o.decision) : "";
    RecordProperty("largest", k.largest);
    RecordProperty("cost_ratio",
                   fmt::format("{:.3f}", o.decision.costMs() / o.decision.phongCostMs()));
    EXPECT_LE(k.largest, c.budget) << c.name() << ": " << mix;
    EXPECT_LE(k.coverageDiffers, allowance(o.phong)) << c.name() << ": " << mix;
    EXPECT_EQ(k.cracks, 0u) << c.name() << ": " << mix;
}

INSTANTIATE_TEST_SUITE_P(Cases, PredictedMatrix, ::testing::ValuesIn(matrix(fullMatrix())),
                         [](const ::testing::TestParamInfo<AutoCase>& param) {
                             return param.param.name();
                         });

// A mixed drawing (docs/auto.md): on the teapot, whose lid knob has a zero normal that no
// Gouraud subdivision follows, the prediction draws the triangles where Gouraud cannot pay for
// itself in Phong and the rest in Gouraud, the two parts sharing their vertices: within budget,
// no crack, cheaper than Phong. The negative control: the same parts with the Phong part drawn
// in Gouraud break the budget, so the Phong part is where it is needed.
TEST(AutoPrediction, MixedDrawingOnTheTeapotWithinBudgetWithoutCracks) {
    const AutoCase c{"teapot:4", 2, 640, 480, Camera::Close, render::BackendKind::Egl};
    const Outcome o = decideAndDraw(c, Decide::Predict);
    ASSERT_EQ(o.decision.primitives.size(), 1u);
    const DrawingChoice& drawing = o.decision.primitives[0].choice().drawing;
    ASSERT_TRUE(drawing.mixed()) << describe(o.decision);
    EXPECT_LT(drawing.phongCount(), o.decision.primitives[0].trianglesBefore);
    ASSERT_EQ(o.scene.instances.size(), 2u); // the Gouraud part, and the Phong part appended
    ASSERT_EQ(o.frame.instanceModes,
              (std::vector<ShadingMode>{ShadingMode::Gouraud, ShadingMode::Phong}));
    const Check k = check(o.chosen, o.phong);
    EXPECT_LE(k.largest, c.budget) << describe(o.decision);
    EXPECT_LE(k.coverageDiffers, allowance(o.phong));
    EXPECT_EQ(k.cracks, 0u);
    EXPECT_LT(o.decision.costMs(), o.decision.phongCostMs());

    Frame allGouraud = o.frame;
    allGouraud.instanceModes.back() = ShadingMode::Gouraud;
    const Check broken = check(drawOn(c.backend)(o.scene, allGouraud), o.phong);
    EXPECT_GT(broken.largest, 2 * c.budget)
        << "the Phong part drawn in Gouraud should miss the budget";
}

// The case the bench found (docs/auto.md, "Contours"): the coarse torus at 1920x1080, where a
// pixel next to its inner contour showed the far side once the contour was cut (3 steps at E =
// 2). With contours left whole it stays within budget (Subdivision.AContourIsNotCut holds the
// rule itself, with its negative control).
TEST(AutoPrediction, TheCoarseTorusAtFullHdKeepsItsContourWhole) {
    RenderSettings settings;
    settings.width = 1920;
    settings.height = 1080;
    const Scene scene = proceduralScene("torus:8");
    const Frame phongFrame = resolveFrame(scene, settings);
    // Priced by the shipped model, whose blocks see the slivers of the contour's fans, the choice
    // never costs more than Phong (issue 38: the cut auto drew here was 1.7x slower in the bench).
    const choice::AutoDecision shipped =
        choice::predictDrawings(scene, phongFrame, 2, choice::costModelShipped("egl"));
    EXPECT_LE(shipped.primitives[0].choice().costMs, shipped.primitives[0].candidates.back().costMs)
        << describe(shipped);
    // Under a model where only Phong's fragments cost, the prediction cuts; drawn, its cut keeps
    // the contour whole and the budget.
    choice::CostModel cutsPay;
    cutsPay.ms[choice::termIndex(ShadingMode::Phong, choice::ModeTerm::Half)] = 1e-5;
    const choice::AutoDecision d = choice::predictDrawings(scene, phongFrame, 2, cutsPay);
    const std::vector<choice::Candidate>& tried = d.primitives[0].candidates;
    const auto cut = std::find_if(tried.begin(), tried.end(), [](const choice::Candidate& c) {
        return c.drawing.subdivides() && c.drawing.contoursWhole;
    });
    ASSERT_NE(cut, tried.end()) << describe(d);
    Frame frame = phongFrame;
    const std::vector<DrawingChoice> choices{cut->drawing};
    const Scene chosen = withChoices(scene, frame, choices);
    const Image phong = drawOn(render::BackendKind::Egl)(scene, phongFrame);
    const Check k = check(drawOn(render::BackendKind::Egl)(chosen, frame), phong);
    EXPECT_LE(k.largest, 2) << describe(d);
    EXPECT_EQ(k.cracks, 0u);
}

// The negative control the prediction is held to: bounding the lighting as if the shininess
// were 2 (a predictor blind to it) lets Gouraud through, cut too coarsely, on the shiny sphere, and
// the image breaks the budget; the real bound keeps it.
TEST(AutoPrediction, IgnoringTheShininessBreaksTheBudgetOnTheShinySphere) {
    AutoCase c{"sphere:16", 2, 640, 480, Camera::Close, render::BackendKind::Egl};
    choice::PredictOptions careless;
    careless.ignoreShininess = true;
    const Outcome wrong = decideAndDraw(c, Decide::Predict, careless);
    EXPECT_NE(wrong.decision.primitives[0].choice().drawing.mode, ShadingMode::Phong)
        << describe(wrong.decision);
    EXPECT_GT(check(wrong.chosen, wrong.phong).largest, c.budget) << describe(wrong.decision);
    RecordProperty("blind",
                   fmt::format("{}, largest {}", wrong.decision.primitives[0].choice().name(),
                               check(wrong.chosen, wrong.phong).largest));
    const Outcome right = decideAndDraw(c, Decide::Predict);
    RecordProperty("bounded",
                   fmt::format("{}, largest {}", right.decision.primitives[0].choice().name(),
                               check(right.chosen, right.phong).largest));
    EXPECT_LE(check(right.chosen, right.phong).largest, c.budget) << describe(right.decision);
}

// A bound is at least what is measured: per primitive, the chosen drawing's a priori bound
// against the largest difference drawn (rounding adds at most one step).
TEST(AutoPrediction, TheBoundIsAtLeastWhatIsMeasured) {
    for (const char* scene : {"sphere:16", "torus:24", "facet", "BoxTextured", "plane:4"}) {
        const AutoCase c{scene, 8, 320, 240, Camera::Close, render::BackendKind::Egl};
        const Outcome o = decideAndDraw(c, Decide::Predict);
        const choice::PhongReference reference =
            choice::phongReference(sceneOf(scene), phongFrameOf(c), drawOn(c.backend));
        const std::vector<choice::Measurement> measured = choice::measureAll(
            sceneOf(scene), phongFrameOf(c), o.decision.choices(), reference, drawOn(c.backend));
        for (std::size_t i = 0; i < measured.size(); ++i) {
            const choice::Candidate& chosen = o.decision.primitives[i].choice();
            EXPECT_LE(measured[i].largest, std::floor(chosen.bound) + 1)
                << scene << ": " << describe(o.decision);
        }
    }
}

// Issue 40 (docs/auto.md "Fewer triangles"): a fine procedural mesh drawn with blocks of its
// cells as two triangles, where the bound allows: within budget and within its bound, no crack,
// the outline the mesh's own, and far fewer triangles than the mesh has.
struct FineCase {
    const char* spec;
    Camera camera;
    bool simplifies; // the choice is a simplified drawing
};

// A fine case's frame: 640x480, its camera.
Frame fineFrame(const Scene& scene, const FineCase& f) {
    RenderSettings settings;
    settings.width = 640;
    settings.height = 480;
    settings.background = vec4(0.1f, 0.1f, 0.1f, 0.0f);
    if (f.camera == Camera::Close) closeCamera(scene, settings);
    return resolveFrame(scene, settings);
}

Outcome predictAndDraw(const Scene& scene, const FineCase& f, int budget,
                       const choice::PredictOptions& options = {}) {
    Outcome o;
    o.frame = fineFrame(scene, f);
    const Frame phongFrame = o.frame;
    o.decision = choice::predictDrawings(scene, phongFrame, budget, choice::costModelShipped("egl"),
                                         options);
    o.scene = withChoices(scene, o.frame, o.decision.choices());
    o.chosen = drawOn(render::BackendKind::Egl)(o.scene, o.frame);
    o.phong = drawOn(render::BackendKind::Egl)(scene, phongFrame);
    return o;
}

TEST(AutoPrediction, AFineMeshIsDrawnWithFewerTrianglesWithinBudget) {
    for (const FineCase& f :
         {FineCase{"torus:256", Camera::Far, true}, FineCase{"sphere:256", Camera::Close, true},
          FineCase{"teapot:32", Camera::Far, false}}) {
        const Scene scene = proceduralScene(f.spec);
        const Outcome o = predictAndDraw(scene, f, 2);
        const choice::Candidate& chosen = o.decision.primitives[0].choice();
        const Check k = check(o.chosen, o.phong);
        RecordProperty(f.spec, fmt::format("{}, {} of {} triangles, bound {:.2f}, largest {}",
                                           chosen.name(), chosen.triangles, scene.triangleCount(),
                                           chosen.bound, k.largest));
        EXPECT_LE(k.largest, 2) << f.spec << ": " << describe(o.decision);
        EXPECT_LE(k.largest, std::floor(chosen.bound) + 1)
            << f.spec << ": " << describe(o.decision);
        EXPECT_LE(k.coverageDiffers, allowance(o.phong)) << f.spec << ": " << describe(o.decision);
        EXPECT_EQ(k.cracks, 0u) << f.spec;
        if (!f.simplifies) continue;
        EXPECT_GT(chosen.blocks.largest, 0) << f.spec << ": " << describe(o.decision);
        EXPECT_LT(chosen.triangles, scene.triangleCount() / 2) << f.spec;
        EXPECT_GT(chosen.blocks.atContours, 0u) << f.spec << ": the outline keeps its cells";
    }
}

// The negative control issue 40 asks for: blocks chosen blind to the silhouette (every ray
// taken head-on, a contour inside a block not asked: PredictOptions::ignoreContours) move the
// outline, and the pixels covered in one image only exceed 0.01% of the image.
TEST(AutoPrediction, IgnoringTheSilhouetteBreaksTheCoverageRule) {
    const FineCase f{"torus:256", Camera::Far, true};
    const Scene scene = proceduralScene(f.spec);
    choice::PredictOptions blind;
    blind.ignoreContours = true;
    const Outcome wrong = predictAndDraw(scene, f, 2, blind);
    const Check broken = check(wrong.chosen, wrong.phong);
    RecordProperty("blind", fmt::format("{}, covered in one only {}, largest {}",
                                        wrong.decision.primitives[0].choice().name(),
                                        broken.coverageDiffers, broken.largest));
    EXPECT_GT(broken.coverageDiffers, allowance(wrong.phong)) << describe(wrong.decision);
    const Outcome right = predictAndDraw(scene, f, 2);
    const Check kept = check(right.chosen, right.phong);
    EXPECT_EQ(kept.coverageDiffers, 0u) << describe(right.decision);
    EXPECT_LE(kept.largest, 2) << describe(right.decision);
    EXPECT_GT(right.decision.primitives[0].choice().blocks.largest, 0) << describe(right.decision);
}

// The same for meshes from files (docs/auto.md "Fewer triangles: meshes from files"): a
// procedural mesh without its layout is simplified patch by patch (choice/patch_bound.h). The
// candidate is drawn whether or not auto would choose it: within budget and within its bound,
// no crack, the outline the mesh's own.
Scene asFromAFile(Scene scene) {
    for (Mesh& mesh : scene.meshes)
        mesh.grid.reset();
    return scene;
}

struct Simplified {
    std::optional<choice::Candidate> candidate;
    Image drawn, phong;
};

Simplified drawSimplified(const Scene& scene, const FineCase& f, int budget,
                          const choice::PredictOptions& options = {}) {
    Frame frame = fineFrame(scene, f);
    const Frame phongFrame = frame;
    const choice::PrimitiveCost cost{scene, scene.meshes[0], frame,
                                     choice::costModelShipped("egl")};
    Simplified s;
    s.candidate = choice::simplifiedCandidate(scene, 0, frame, budget - 1.0 / 64.0, cost, options);
    s.phong = drawOn(render::BackendKind::Egl)(scene, phongFrame);
    if (!s.candidate) return s;
    const DrawingChoice drawing = s.candidate->drawing;
    s.drawn = drawOn(render::BackendKind::Egl)(
        withChoices(scene, frame, std::span<const DrawingChoice>(&drawing, 1)), frame);
    return s;
}

TEST(AutoPrediction, AFineMeshFromAFileIsDrawnWithFewerTrianglesWithinBudget) {
    for (const FineCase& f :
         {FineCase{"torus:256", Camera::Far, true}, FineCase{"sphere:256", Camera::Close, true},
          FineCase{"teapot:32", Camera::Far, true}}) {
        const Scene scene = asFromAFile(proceduralScene(f.spec));
        const Simplified s = drawSimplified(scene, f, 2);
        ASSERT_TRUE(s.candidate) << f.spec << ": no patch simplified";
        const choice::Candidate& c = *s.candidate;
        const Check k = check(s.drawn, s.phong);
        const choice::SimplifiedBlocks& b = c.blocks;
        RecordProperty(f.spec, fmt::format("{} of {} triangles, {} of {} patches, bound {:.2f}, "
                                           "largest {}",
                                           c.triangles, scene.triangleCount(), b.cellsCoarse,
                                           b.cells, c.bound, k.largest));
        EXPECT_TRUE(b.patches) << f.spec;
        EXPECT_LE(k.largest, 2) << f.spec;
        EXPECT_LE(k.largest, std::floor(c.bound) + 1) << f.spec;
        EXPECT_LE(k.coverageDiffers, allowance(s.phong)) << f.spec;
        EXPECT_EQ(k.cracks, 0u) << f.spec;
        EXPECT_LT(c.triangles, scene.triangleCount() * 9 / 10) << f.spec;
        EXPECT_GT(b.atContours, 0u) << f.spec << ": the outline keeps its patches";
    }
}

// The negative control for meshes from files: patches chosen blind to the silhouette (with E = 8,
// so coarser levels, the torus close) move the outline past 0.01% of the image; chosen as the
// bound says (E = 2), no pixel is covered in one only.
TEST(AutoPrediction, IgnoringTheSilhouetteOfAFilesMeshBreaksTheCoverageRule) {
    const FineCase f{"torus:256", Camera::Close, true};
    const Scene scene = asFromAFile(proceduralScene(f.spec));
    choice::PredictOptions blind;
    blind.ignoreContours = true;
    const Simplified wrong = drawSimplified(scene, f, 8, blind);
    ASSERT_TRUE(wrong.candidate);
    const Check broken = check(wrong.drawn, wrong.phong);
    RecordProperty("blind", fmt::format("covered in one only {}, largest {}",
                                        broken.coverageDiffers, broken.largest));
    EXPECT_GT(broken.coverageDiffers, allowance(wrong.phong));
    const Simplified right = drawSimplified(scene, f, 2);
    ASSERT_TRUE(right.candidate);
    const Check kept = check(right.drawn, right.phong);
    EXPECT_EQ(kept.coverageDiffers, 0u);
    EXPECT_LE(kept.largest, 2);
}

// The check above can fail: Gouraud on the mesh as it is (what auto must not choose on the
// sphere) is far over budget, and a triangle taken out of a subdivided mesh is a crack.
TEST(AutoChecks, CatchADrawingOverBudgetAndACrack) {
    AutoCase c{"sphere:16", 2, 160, 120, Camera::Close, render::BackendKind::Egl};
    const Scene& scene = sceneOf(c.scene);
    const Frame phongFrame = phongFrameOf(c);
    Frame gouraud = phongFrame;
    gouraud.mode = ShadingMode::Gouraud;
    const Image phong = drawOn(c.backend)(scene, phongFrame);
    EXPECT_GT(check(drawOn(c.backend)(scene, gouraud), phong).largest, 2 * c.budget);

    Outcome o = decideAndDraw(c);
    ASSERT_TRUE(o.decision.primitives[0].choice().drawing.subdivides()) << describe(o.decision);
    ASSERT_EQ(check(o.chosen, phong).cracks, 0u);
    // The triangle of the cut mesh under the image's centre goes (the reference names it).
    std::vector<ref::PixelSource> sources;
    ref::RefOptions options;
    options.sources = &sources;
    ref::renderReference(o.scene, choice::measuringFrame(o.frame), options);
    const ref::PixelSource centre =
        sources[static_cast<std::size_t>(c.height / 2) * c.width + c.width / 2];
    ASSERT_EQ(centre.instance, 0u);
    Mesh& cut = o.scene.meshes[o.scene.instances[0].mesh];
    const auto first = cut.indices.begin() + static_cast<std::ptrdiff_t>(3 * centre.triangle);
    cut.indices.erase(first, first + 3);
    const std::size_t cracks = check(drawOn(c.backend)(o.scene, o.frame), phong).cracks;
    EXPECT_GT(cracks, 0u);
}

TEST(AutoChoices, FlatOnTheFacet) {
    for (Camera camera : {Camera::Far}) {
        const AutoCase c{"facet", 2, 640, 480, camera, render::BackendKind::Egl};
        const Outcome o = decideAndDraw(c);
        ASSERT_EQ(o.decision.primitives.size(), 1u);
        const choice::PrimitiveDecision& p = o.decision.primitives[0];
        EXPECT_EQ(p.choice().drawing.mode, ShadingMode::Flat) << describe(o.decision);
        EXPECT_EQ(p.largest, 0);
        EXPECT_GT(p.pixels, 10000u);
    }
}

TEST(AutoChoices, PhongOrFineSubdivisionNearATightHighlight) {
    // Shininess 512 on the 16-segment sphere seen close: the highlight is narrower than a
    // triangle, so neither flat nor Gouraud as it is can stay within 2 steps.
    AutoCase c{"sphere:16", 2, 320, 240, Camera::Close, render::BackendKind::Egl};
    c.shininess = 512.0f;
    const Outcome o = decideAndDraw(c);
    const choice::Candidate& chosen = o.decision.primitives[0].choice();
    EXPECT_TRUE(chosen.drawing.mode == ShadingMode::Phong || chosen.drawing.subdivides())
        << describe(o.decision);
    if (chosen.drawing.subdivides()) {
        // Fine where the highlight is: the triangle under Phong's brightest pixel is cut at
        // least 4 times, and more finely than the coarsest (adaptive, not uniform).
        const choice::PhongReference reference =
            choice::phongReference(sceneOf(c.scene), phongFrameOf(c), drawOn(c.backend));
        std::size_t brightest = 0;
        int brightness = -1;
        for (std::size_t i = 0; i < reference.sources.size(); ++i) {
            const Rgba8 p =
                reference.image.at(static_cast<int>(i % c.width), static_cast<int>(i / c.width));
            if (p.a != 0 && p.r + p.g + p.b > brightness) {
                brightness = p.r + p.g + p.b;
                brightest = i;
            }
        }
        const std::vector<int>& levels = chosen.drawing.levels;
        const int atHighlight = levels.at(reference.sources[brightest].triangle);
        EXPECT_GE(atHighlight, 4) << describe(o.decision);
        EXPECT_GT(atHighlight, *std::min_element(levels.begin(), levels.end()))
            << describe(o.decision);
    }
    EXPECT_LE(check(o.chosen, o.phong).largest, c.budget);
}

TEST(AutoChoices, BudgetZeroIsPhongItselfAndALargerBudgetNeverCostsMore) {
    AutoCase c{"torus:24", 0, 320, 240, Camera::Far, render::BackendKind::Egl};
    const Outcome zero = decideAndDraw(c);
    EXPECT_EQ(zero.decision.imagesDrawn, 0);
    EXPECT_EQ(zero.decision.primitives[0].choice().drawing.mode, ShadingMode::Phong);
    EXPECT_EQ(check(zero.chosen, zero.phong).largest, 0);
    double previous = zero.decision.phongCostMs() + 1.0;
    for (int budget : {1, 2, 4, 8, 32}) {
        c.budget = budget;
        const Outcome o = decideAndDraw(c);
        EXPECT_LE(o.decision.costMs(), previous + 1e-9) << "budget " << budget;
        previous = o.decision.costMs();
    }
}

// GPU and CPU agree on the auto image as they do on the other modes (the pixel suite's rule):
// the choice made on egl, drawn by egl and by the reference.
TEST(AutoChoices, GpuAndCpuAgreeOnTheAutoImage) {
    for (const char* scene : {"sphere:16", "BoxTextured", "2CylinderEngine", "torus:24"}) {
        const AutoCase c{scene, 2, 400, 300, Camera::Close, render::BackendKind::Egl};
        const Outcome o = decideAndDraw(c);
        const Image cpu = drawOn(render::BackendKind::Cpu)(o.scene, o.frame);
        const Agreement agreement = measureAgreement(o.chosen, cpu);
        EXPECT_EQ(checkAgreement(agreement, llvmpipeTolerance()), "")
            << scene << ": " << agreement.summary();
    }
}

// `render --mode auto --json` and `--explain`, field by field, against the decision made here
// for the same scene and settings (the built-in sphere at 200x150, the default light).
std::string runShadelab(const std::string& arguments, int* exitCode) {
    const std::string command = std::string(SHADELAB_BINARY) + " " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    std::string out;
    std::array<char, 4096> buffer{};
    while (pipe && fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
        out += buffer.data();
    const int status = pipe ? pclose(pipe) : -1;
    *exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return out;
}

// `render --mode auto --json --verify` of a procedural scene at a size and budget (and `extra`
// options), and the same scene and Phong frame here, for the decision made in-process.
struct AutoRun {
    std::string png, options;
    int exitCode = -1;
    nlohmann::json document;
    Scene scene;
    Frame phongFrame;
};

AutoRun runAuto(const std::string& spec, int width, int height, int budget,
                const std::string& extra, const std::string& name) {
    const fs::path dir = fs::path(::testing::TempDir()) / "shadelab-auto-cli";
    fs::create_directories(dir);
    AutoRun run;
    run.png = (dir / name).string();
    run.options = fmt::format("--procedural {} --size {}x{} --max-error {} {} -o {}", spec, width,
                              height, budget, extra, run.png);
    const std::string json =
        runShadelab("render --mode auto --json --verify " + run.options, &run.exitCode);
    if (run.exitCode == 0)
        run.document = nlohmann::json::parse(json);
    else
        ADD_FAILURE() << json;
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    run.scene = proceduralScene(spec);
    run.phongFrame = resolveFrame(run.scene, settings);
    return run;
}

// `render --mode auto --explain` with the run's options: its lines.
std::vector<std::string> explainLines(const AutoRun& run) {
    int exitCode = -1;
    const std::string text = runShadelab("render --mode auto --explain " + run.options, &exitCode);
    EXPECT_EQ(exitCode, 0) << text;
    std::istringstream lines(text);
    std::vector<std::string> rows;
    for (std::string line; std::getline(lines, line);)
        rows.push_back(line);
    return rows;
}

TEST(AutoCommandLine, OracleJsonAndExplainSayWhatWasDecided) {
    const AutoRun run = runAuto("torus:24", 200, 150, 4, "--oracle", "auto.png");
    ASSERT_EQ(run.exitCode, 0);
    const nlohmann::json& d = run.document;
    const std::string& png = run.png;
    const Scene& scene = run.scene;
    const Frame& phongFrame = run.phongFrame;

    // The same decision in-process.
    const choice::AutoDecision decision = choice::chooseDrawings(
        scene, phongFrame, 4, choice::costModelShipped("egl"), drawOn(render::BackendKind::Egl));
    ASSERT_EQ(decision.primitives.size(), 1u);
    const choice::PrimitiveDecision& p = decision.primitives[0];

    EXPECT_EQ(d.at("wrote"), nlohmann::json::array({png}));
    const nlohmann::json& a = d.at("auto");
    EXPECT_EQ(a.at("backend"), "egl");
    EXPECT_EQ(a.at("max_error"), 4);
    EXPECT_EQ(a.at("mix"), "1 " + p.choice().name());
    EXPECT_EQ(a.at("images_drawn"), decision.imagesDrawn);
    EXPECT_EQ(a.at("decided_by"), "oracle");
    EXPECT_GT(a.at("decide_ms").get<double>(), 0.0);
    EXPECT_EQ(a.at("image_pixels"), 200 * 150);
    EXPECT_EQ(a.at("covered_in_one_only"), decision.coveredInOneOnly);
    EXPECT_NEAR(a.at("cost_ms").get<double>(), decision.costMs(), 1e-9);
    EXPECT_NEAR(a.at("phong_cost_ms").get<double>(), decision.phongCostMs(), 1e-9);
    ASSERT_EQ(a.at("primitives").size(), 1u);
    const nlohmann::json& j = a.at("primitives")[0];
    EXPECT_EQ(j.at("instance"), 0);
    EXPECT_EQ(j.at("mesh"), scene.meshes[0].name);
    EXPECT_EQ(j.at("triangles"), scene.meshes[0].triangleCount());
    EXPECT_EQ(j.at("triangles_drawn"), p.choice().triangles);
    EXPECT_EQ(j.at("pixels"), p.pixels);
    EXPECT_EQ(j.at("chosen"), p.choice().name());
    EXPECT_EQ(j.at("mode"), toString(p.choice().drawing.mode));
    EXPECT_EQ(j.at("largest"), p.largest);
    EXPECT_LE(j.at("largest").get<int>(), 4);
    EXPECT_EQ(j.at("covered_in_one_only"), p.coveredInOneOnly);
    ASSERT_EQ(j.at("candidates").size(), p.candidates.size());
    for (std::size_t i = 0; i < p.candidates.size(); ++i) {
        const nlohmann::json& c = j.at("candidates")[i];
        const choice::Candidate& e = p.candidates[i];
        EXPECT_EQ(c.at("drawing"), e.name());
        EXPECT_EQ(c.at("mode"), toString(e.drawing.mode));
        EXPECT_EQ(c.at("triangles"), e.triangles);
        EXPECT_EQ(c.at("largest"), e.largest);
        EXPECT_EQ(c.at("covered_in_one_only"), e.coveredInOneOnly);
        EXPECT_NEAR(c.at("cost_ms").get<double>(), e.costMs, 1e-9);
        EXPECT_EQ(c.at("within_budget"), e.withinBudget);
        EXPECT_TRUE(c.at("bound").is_null()); // measured, not predicted
    }
    // The torus is neither flat- nor Gouraud-exact at 4 steps: more than those two were tried.
    EXPECT_GE(p.candidates.size(), 3u);
    const nlohmann::json& v = d.at("verify");
    EXPECT_EQ(v.at("backend"), "egl");
    EXPECT_EQ(v.at("max_error"), 4);
    EXPECT_EQ(v.at("within_budget"), true);
    EXPECT_EQ(v.at("primitives")[0].at("largest"), p.largest);
    EXPECT_FALSE(v.contains("oracle")); // the choice is the oracle's already

    // --explain: the header, the column names, one row per primitive with its figures.
    const std::vector<std::string> rows = explainLines(run);
    ASSERT_EQ(rows.size(), 6u);
    EXPECT_EQ(rows[0], "wrote " + png);
    EXPECT_EQ(rows[5].rfind("frame predicted ", 0), 0u) << rows[5];
    EXPECT_NE(rows[5].find("; cost model: "), std::string::npos) << rows[5];
    EXPECT_EQ(
        rows[1].rfind(
            fmt::format(
                "auto, within 4 steps of phong on egl: 1 {} (1 primitives); cost {:.3f} ms, "
                "phong {:.3f} ms; {} images drawn to decide",
                p.choice().name(), decision.costMs(), decision.phongCostMs(), decision.imagesDrawn),
            0),
        0u)
        << rows[1];
    std::istringstream header(rows[2]);
    std::vector<std::string> columns;
    for (std::string word; header >> word;)
        columns.push_back(word);
    EXPECT_EQ(std::vector<std::string>(columns.begin(), columns.begin() + 7),
              (std::vector<std::string>{"primitive", "triangles", "drawn", "pixels", "chosen",
                                        "largest", "cost"}));
    std::istringstream row(rows[3]);
    std::vector<std::string> t;
    for (std::string word; row >> word;)
        t.push_back(word);
    const std::string chosen = p.choice().name();
    const std::size_t nameWords =
        static_cast<std::size_t>(std::count(chosen.begin(), chosen.end(), ' ')) + 1;
    ASSERT_GE(t.size(), 7 + nameWords) << rows[3];
    EXPECT_EQ(t[0], "0");
    EXPECT_EQ(t[1], scene.meshes[0].name);
    EXPECT_EQ(t[2], std::to_string(scene.meshes[0].triangleCount()));
    EXPECT_EQ(t[3], std::to_string(p.choice().triangles));
    EXPECT_EQ(t[4], std::to_string(p.pixels));
    std::string name = t[5];
    for (std::size_t w = 1; w < nameWords; ++w)
        name += " " + t[5 + w];
    EXPECT_EQ(name, chosen);
    EXPECT_EQ(t[5 + nameWords], std::to_string(p.largest));
    EXPECT_EQ(t[6 + nameWords], fmt::format("{:.3f}", p.choice().costMs));
    std::string tried;
    for (const choice::Candidate& c : p.candidates)
        tried += fmt::format("{}{} {}{} {:.3f} ms", tried.empty() ? "" : ", ", c.name(), c.largest,
                             c.withinBudget ? "*" : "", c.costMs);
    EXPECT_EQ(rows[3].substr(rows[3].size() - tried.size()), tried) << rows[3];
    EXPECT_EQ(
        rows[4].rfind(
            fmt::format("pixels covered in only one of the chosen and the phong image: {} of 30000",
                        decision.coveredInOneOnly),
            0),
        0u)
        << rows[4];
}

// The default, the prediction: `--json --verify` says what was predicted (the bounds, nothing
// drawn), what it measured, and what the oracle would have chosen, each against the same
// decisions made here; `--explain` prints the bounds.
TEST(AutoCommandLine, PredictionJsonVerifyAndExplainSayWhatWasPredicted) {
    const AutoRun run = runAuto("sphere:16", 640, 480, 4, "", "predicted.png");
    ASSERT_EQ(run.exitCode, 0);
    const nlohmann::json& d = run.document;
    const Scene& scene = run.scene;
    const Frame& phongFrame = run.phongFrame;
    const choice::CostModel cost = choice::costModelShipped("egl");
    const choice::AutoDecision predicted = choice::predictDrawings(scene, phongFrame, 4, cost);
    const choice::AutoDecision oracle =
        choice::chooseDrawings(scene, phongFrame, 4, cost, drawOn(render::BackendKind::Egl));
    ASSERT_EQ(predicted.primitives.size(), 1u);
    const choice::PrimitiveDecision& p = predicted.primitives[0];
    // The sphere at 640x480 is not Gouraud-exact at 4 steps: the prediction cuts it.
    ASSERT_TRUE(p.choice().drawing.subdivides()) << p.choice().name();

    const nlohmann::json& a = d.at("auto");
    EXPECT_EQ(a.at("decided_by"), "prediction");
    EXPECT_EQ(a.at("images_drawn"), 0);
    EXPECT_EQ(a.at("mix"), predicted.mix());
    EXPECT_TRUE(a.at("covered_in_one_only").is_null());
    EXPECT_NEAR(a.at("cost_ms").get<double>(), predicted.costMs(), 1e-9);
    const nlohmann::json& j = a.at("primitives")[0];
    EXPECT_EQ(j.at("chosen"), p.choice().name());
    EXPECT_EQ(j.at("triangles_drawn"), p.choice().triangles);
    EXPECT_EQ(j.at("pixels"), p.pixels);
    EXPECT_TRUE(j.at("largest").is_null()); // nothing drawn
    EXPECT_NEAR(j.at("bound").get<double>(), p.choice().bound, 1e-9);
    EXPECT_LT(j.at("bound").get<double>(), 4.0);
    ASSERT_EQ(j.at("candidates").size(), p.candidates.size());
    for (std::size_t i = 0; i < p.candidates.size(); ++i) {
        const nlohmann::json& c = j.at("candidates")[i];
        EXPECT_EQ(c.at("drawing"), p.candidates[i].name());
        EXPECT_EQ(c.at("within_budget"), p.candidates[i].withinBudget);
        if (std::isfinite(p.candidates[i].bound))
            EXPECT_NEAR(c.at("bound").get<double>(), p.candidates[i].bound, 1e-9);
        else
            EXPECT_TRUE(c.at("bound").is_null());
    }

    // --verify: measured within the budget and within the bound; the oracle's choice beside it.
    const nlohmann::json& v = d.at("verify");
    EXPECT_EQ(v.at("within_budget"), true);
    EXPECT_EQ(v.at("within_bound"), true);
    const nlohmann::json& vp = v.at("primitives")[0];
    EXPECT_LE(vp.at("largest").get<int>(), 4);
    EXPECT_LT(vp.at("largest").get<double>(), vp.at("bound").get<double>() + 1.0 + 1.0 / 64.0);
    EXPECT_EQ(vp.at("oracle").at("chosen"), oracle.primitives[0].choice().name());
    EXPECT_EQ(vp.at("oracle").at("triangles_drawn"), oracle.primitives[0].choice().triangles);
    EXPECT_EQ(vp.at("oracle").at("largest"), oracle.primitives[0].largest);
    EXPECT_EQ(v.at("oracle").at("mix"), oracle.mix());
    EXPECT_EQ(v.at("oracle").at("images_drawn"), oracle.imagesDrawn);
    EXPECT_NEAR(v.at("oracle").at("cost_ms").get<double>(), oracle.costMs(), 1e-9);

    // --explain: the bound column, the chosen drawing's bound, nothing drawn to decide.
    const std::vector<std::string> rows = explainLines(run);
    ASSERT_EQ(rows.size(), 6u);
    EXPECT_EQ(rows[5].rfind(fmt::format("frame predicted {:.3f} ms, in phong {:.3f} ms",
                                        a.at("frame_ms").get<double>(),
                                        a.at("phong_frame_ms").get<double>()),
                            0),
              0u)
        << rows[5];
    EXPECT_GT(a.at("frame_ms").get<double>(), 0.0);
    EXPECT_EQ(a.at("cost_model"), "shipped"); // the tests' environment names no calibration
    EXPECT_EQ(
        rows[1].rfind(
            fmt::format("auto, within 4 steps of phong on egl: {} (1 primitives); cost {:.3f} ms, "
                        "phong {:.3f} ms; predicted in ",
                        predicted.mix(), predicted.costMs(), predicted.phongCostMs()),
            0),
        0u)
        << rows[1];
    EXPECT_NE(rows[1].find("nothing drawn to decide"), std::string::npos) << rows[1];
    std::istringstream header(rows[2]);
    std::vector<std::string> columns;
    for (std::string word; header >> word;)
        columns.push_back(word);
    ASSERT_GE(columns.size(), 7u);
    EXPECT_EQ(columns[5], "bound");
    EXPECT_NE(rows[3].find(fmt::format("{:.2f}", p.choice().bound)), std::string::npos) << rows[3];
    EXPECT_NE(rows[3].find(p.choice().name()), std::string::npos) << rows[3];
}

} // namespace
} // namespace shadelab
