// The viewer's parts that need no window: the key script (viewer/keys.h) and auto's chooser
// (viewer/auto_chooser.h: the question a frame asks, the newest request worked on, the choice
// the prediction makes). The window itself is tests/window/window_test.sh.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "choice/auto_choice.h"
#include "choice/cost_model.h"
#include "core/error.h"
#include "core/text.h"
#include "scene/builtin_scene.h"
#include "scene/procedural_scene.h"
#include "shading/frame.h"
#include "viewer/auto_chooser.h"
#include "viewer/keys.h"
#include "viewer/panes.h"

namespace shadelab::viewer {
namespace {

TEST(ViewerKeys, AScriptRepeatsAKeyWithNameStarN) {
    const std::vector<Action> script = parseKeyList("A,Left*3,+,PgUp*2,-*2,S");
    const std::vector<Action> expected = {Action::Auto,      Action::OrbitLeft,  Action::OrbitLeft,
                                          Action::OrbitLeft, Action::BudgetUp,   Action::ZoomIn,
                                          Action::ZoomIn,    Action::BudgetDown, Action::BudgetDown,
                                          Action::Screenshot};
    EXPECT_EQ(script, expected);
    EXPECT_EQ(parseKeyList("left*1,pgdn"),
              (std::vector<Action>{Action::OrbitLeft, Action::ZoomOut}));
}

TEST(ViewerKeys, ABadCountOrNameIsRefusedNamingIt) {
    for (const char* bad :
         {"Left*0", "Left*", "Left*x", "Left*-1", "Left*99999999", "Nope*2", "*3"}) {
        try {
            parseKeyList(bad);
            ADD_FAILURE() << bad << " was accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(std::string("--keys '") + bad + "'"),
                      std::string::npos)
                << e.what();
        }
    }
    EXPECT_THROW(parseKeyList("Left*600000,Left*600000"), Error); // over a million presses
}

TEST(ViewerKeys, StepsRepeatAndSwitchesDoNot) {
    for (Action a : {Action::BudgetUp, Action::BudgetDown, Action::OrbitUp, Action::ZoomOut,
                     Action::ShininessUp})
        EXPECT_TRUE(repeats(a));
    for (Action a :
         {Action::Auto, Action::Phong, Action::Screenshot, Action::ToggleTexture, Action::Quit})
        EXPECT_FALSE(repeats(a));
}

TEST(ViewerKeys, ThePanesAndTheTessellationHaveKeys) {
    EXPECT_EQ(parseKeyList("V,<,>*2"),
              (std::vector<Action>{Action::TogglePanes, Action::TessellationDown,
                                   Action::TessellationUp, Action::TessellationUp}));
    // A scene made again is no step to hold down.
    EXPECT_FALSE(repeats(Action::TessellationUp));
    EXPECT_FALSE(repeats(Action::TogglePanes));
}

TEST(ViewerPanes, ALabelsCountIsGroupedInThousands) {
    EXPECT_EQ(withThousands(0), "0");
    EXPECT_EQ(withThousands(999), "999");
    EXPECT_EQ(withThousands(1000), "1,000");
    EXPECT_EQ(withThousands(2304), "2,304");
    EXPECT_EQ(withThousands(16777216), "16,777,216");
}

TEST(ViewerPanes, ColumnsOfEqualWidthUnderABandOfTheirOwn) {
    const PaneLayout three = paneLayout(720, 300, 3);
    ASSERT_EQ(three.scenes.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        const WindowRect& scene = three.scenes[static_cast<std::size_t>(i)];
        const WindowRect& label = three.labels[static_cast<std::size_t>(i)];
        EXPECT_EQ(scene.x, 240 * i);
        EXPECT_EQ(scene.y, 0); // GL's window coordinates: the scene at the bottom
        EXPECT_EQ(scene.width, 240);
        EXPECT_EQ(scene.height, 280);
        EXPECT_EQ(label.x, scene.x);
        EXPECT_EQ(label.y, 280);
        EXPECT_EQ(label.height, 20);
    }
    // The band follows the height, between 20 and 48 pixels; columns left over stay empty.
    EXPECT_EQ(labelBandHeight(1080), 48);
    EXPECT_EQ(labelBandHeight(480), 30);
    const PaneLayout wide = paneLayout(1921, 1080, 3);
    EXPECT_EQ(wide.scenes.back().x + wide.scenes.back().width, 1920);
    EXPECT_EQ(wide.scenes.front().height, 1032);
    // Too small for a pane: none.
    EXPECT_TRUE(paneLayout(2, 300, 3).scenes.empty());
    EXPECT_TRUE(paneLayout(300, 20, 3).scenes.empty());
}

Frame frameOf(const Scene& scene, RenderSettings settings) { return resolveFrame(scene, settings); }

// Asks for the scene from each eye in turn, as a drag does; the last request's number and frame.
std::uint64_t askForCameras(AutoChooser& chooser, const Scene& scene, RenderSettings settings,
                            const std::vector<dvec3>& eyes, int budget, Frame& newest) {
    std::uint64_t last = 0;
    for (const dvec3& eye : eyes) {
        settings.eye = eye;
        newest = frameOf(scene, settings);
        last = chooser.request(scene, newest, budget);
    }
    return last;
}

TEST(AutoChooser, AFrameAsksSomethingNewOnlyWhenWhatThePredictionReadsChanges) {
    const Scene scene = builtinScene();
    RenderSettings settings;
    const Frame base = frameOf(scene, settings);
    Frame other = base;
    other.mode = ShadingMode::Flat;
    other.instanceModes = {ShadingMode::Gouraud};
    EXPECT_TRUE(sameChoiceInputs(base, other))
        << "the mode is what auto decides, not what it reads";

    const auto differs = [&](auto change, const char* what) {
        RenderSettings s = settings;
        change(s);
        EXPECT_FALSE(sameChoiceInputs(base, frameOf(scene, s))) << what;
    };
    differs([](RenderSettings& s) { s.eye = dvec3(0.0, 0.0, 3.0); }, "the camera");
    differs([](RenderSettings& s) { s.width = 640; }, "the size");
    differs([](RenderSettings& s) { s.lightPositionEye = vec3(1.0f, 2.0f, 3.0f); }, "the light");
    differs([](RenderSettings& s) { s.shininess = 64.0f; }, "the shininess");
    differs([](RenderSettings& s) { s.normals = NormalSource::Face; }, "the normals");
    differs([](RenderSettings& s) { s.specularGuard = true; }, "the guard");
}

TEST(AutoChooser, TheChoiceIsThePredictionOfTheNewestRequest) {
    const Scene scene = builtinScene();
    const choice::CostModel& cost = choice::costModelShipped("egl");
    AutoChooser chooser(cost);
    RenderSettings settings;
    settings.width = 400;
    settings.height = 300;
    // Three cameras asked for in a row: the last is the one waited for.
    Frame newest;
    const std::uint64_t last = askForCameras(
        chooser, scene, settings, {{0.0, 0.0, 8.0}, {0.0, 0.0, 5.0}, {0.0, 0.0, 3.0}}, 2, newest);
    const AutoChoice made = chooser.waitForNewest();
    EXPECT_EQ(made.request, last);
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_EQ(made.source, &scene);
    EXPECT_TRUE(sameChoiceInputs(made.frame, newest));

    const choice::AutoDecision direct = choice::predictDrawings(scene, newest, 2, cost);
    EXPECT_EQ(made.decision.mix(), direct.mix());
    Frame drawn = newest;
    const Scene expected = withChoices(scene, drawn, direct.choices());
    ASSERT_TRUE(made.scene) << "the built-in sphere is cut (" << direct.mix() << ")";
    EXPECT_EQ(made.scene->triangleCount(), expected.triangleCount());
    EXPECT_EQ(made.trianglesDrawn, expected.triangleCount());
    EXPECT_EQ(made.instanceModes, drawn.instanceModes);
    EXPECT_FALSE(chooser.take()) << "a choice is handed out once";
    EXPECT_GE(chooser.predictionTimesMs().size(), 1u);
    EXPECT_LE(chooser.predictionTimesMs().size(), 3u);
}

TEST(AutoChooser, AChoiceThatCutsNothingDrawsTheSceneItselfInItsModes) {
    // Budget 0 is Phong everywhere: no scene of its own, one mode per instance.
    const Scene scene = proceduralScene("torus:16");
    AutoChooser chooser(choice::costModelShipped("egl"));
    chooser.request(scene, frameOf(scene, RenderSettings{}), 0);
    const AutoChoice made = chooser.waitForNewest();
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_FALSE(made.scene);
    EXPECT_EQ(made.instanceModes,
              std::vector<ShadingMode>(scene.instances.size(), ShadingMode::Phong));
    EXPECT_EQ(made.trianglesDrawn, scene.triangleCount());
}

TEST(AutoChooser, AFrameAutoCannotChooseForIsReportedNotThrown) {
    const Scene scene = builtinScene();
    RenderSettings settings;
    settings.interpolation = Interpolation::Screen;
    AutoChooser chooser(choice::costModelShipped("egl"));
    chooser.request(scene, frameOf(scene, settings), 2);
    const AutoChoice made = chooser.waitForNewest();
    EXPECT_NE(made.error.find("screen"), std::string::npos) << made.error;
    EXPECT_FALSE(made.scene);
}

} // namespace
} // namespace shadelab::viewer

namespace shadelab::viewer {
namespace {

// A mesh as a file gives it, without a procedural layout (drawn with fewer triangles through
// its patches: choice/patch_bound.h).
Scene withoutLayout(Scene scene) {
    for (Mesh& mesh : scene.meshes)
        mesh.grid.reset();
    return scene;
}

// A mesh from a file coloured per vertex: no drawing with fewer triangles is tried
// (choice::maySimplify), so a choice of Phong by cost holds.
Scene colouredPerVertex(Scene scene) {
    for (Mesh& mesh : scene.meshes) {
        mesh.grid.reset();
        mesh.colors.assign(mesh.positions.size(), vec4(1.0f));
    }
    return scene;
}

// The 32x24 window's settings, and what the chooser made of `scene` in it.
RenderSettings smallWindow() {
    RenderSettings settings;
    settings.width = 32;
    settings.height = 24;
    return settings;
}

AutoChoice chosenInSmallWindow(const Scene& scene, const choice::CostModel& cost) {
    AutoChooser chooser(cost);
    chooser.request(scene, frameOf(scene, smallWindow()), 2);
    return chooser.waitForNewest();
}

// A fine mesh in a small window: no drawing of its own triangles is cheaper than Phong at any
// camera that shows it whole, so the choice is not predicted again as the camera turns (the
// bench's largest mesh at 800x600 is such a case: torus:1024), where the mesh cannot be drawn
// with fewer triangles.
TEST(AutoChooser, APhongByCostChoiceHoldsAsTheCameraTurnsAndIsWhatThePredictionChooses) {
    const Scene scene =
        colouredPerVertex(proceduralScene("torus:512")); // 131,072 vertices in 768 pixels
    const choice::CostModel& cost = choice::costModelShipped("egl");
    RenderSettings settings = smallWindow();
    const AutoChoice made = chosenInSmallWindow(scene, cost);
    ASSERT_TRUE(made.error.empty()) << made.error;
    ASSERT_TRUE(made.phongByCost) << made.decision.mix();
    EXPECT_EQ(made.decision.mix(), "1 phong");

    settings.eye = dvec3(2.0, 3.0, 4.0); // another viewpoint, the whole torus still in view
    const Frame turned = frameOf(scene, settings);
    EXPECT_FALSE(sameChoiceInputs(made.frame, turned));
    EXPECT_TRUE(made.holdsFor(scene, turned, 2, cost));
    EXPECT_EQ(choice::predictDrawings(scene, turned, 2, cost).mix(), "1 phong")
        << "holdsFor said what the prediction says";

    EXPECT_FALSE(made.holdsFor(scene, turned, 3, cost)) << "another budget";
    const Scene other = colouredPerVertex(proceduralScene("torus:512"));
    EXPECT_FALSE(made.holdsFor(other, turned, 2, cost)) << "another scene";
    settings.width = 1920;
    settings.height = 1080;
    settings.eye.reset();
    EXPECT_FALSE(made.holdsFor(scene, frameOf(scene, settings), 2, cost))
        << "a window large enough for Gouraud to pay";
}

// The same mesh with its layout: fewer triangles are cheaper than Phong there, so Phong by cost
// does not hold, and the choice is predicted again as the camera turns.
TEST(AutoChooser, AFineProceduralMeshInASmallWindowIsDrawnWithFewerTriangles) {
    const Scene scene = proceduralScene("torus:512");
    const choice::CostModel& cost = choice::costModelShipped("egl");
    RenderSettings settings = smallWindow();
    const AutoChoice made = chosenInSmallWindow(scene, cost);
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_FALSE(made.phongByCost);
    EXPECT_NE(made.decision.mix().find("coarse"), std::string::npos) << made.decision.mix();
    EXPECT_LT(made.trianglesDrawn, scene.triangleCount() / 4);
    settings.eye = dvec3(2.0, 3.0, 4.0);
    EXPECT_FALSE(made.holdsFor(scene, frameOf(scene, settings), 2, cost));
}

// The same mesh as a file gives it: its patches simplified (choice/patch_bound.h), so fewer
// triangles there too, and the choice is predicted again as the camera turns.
TEST(AutoChooser, AFineMeshFromAFileInASmallWindowIsDrawnWithFewerTriangles) {
    const Scene scene = withoutLayout(proceduralScene("torus:512"));
    const choice::CostModel& cost = choice::costModelShipped("egl");
    RenderSettings settings = smallWindow();
    const AutoChoice made = chosenInSmallWindow(scene, cost);
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_FALSE(made.phongByCost);
    EXPECT_NE(made.decision.mix().find("simplified"), std::string::npos) << made.decision.mix();
    EXPECT_LT(made.trianglesDrawn, scene.triangleCount() * 3 / 4);
    settings.eye = dvec3(2.0, 3.0, 4.0);
    EXPECT_FALSE(made.holdsFor(scene, frameOf(scene, settings), 2, cost));
}

TEST(AutoChooser, ACutChoiceHoldsOnlyForItsOwnCamera) {
    const Scene scene = builtinScene();
    const choice::CostModel& cost = choice::costModelShipped("egl");
    RenderSettings settings;
    AutoChooser chooser(cost);
    chooser.request(scene, frameOf(scene, settings), 2);
    const AutoChoice made = chooser.waitForNewest();
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_FALSE(made.phongByCost);
    EXPECT_TRUE(made.holdsFor(scene, frameOf(scene, settings), 2, cost));
    settings.eye = dvec3(0.5, 0.5, 3.0);
    EXPECT_FALSE(made.holdsFor(scene, frameOf(scene, settings), 2, cost));
}

} // namespace
} // namespace shadelab::viewer

namespace shadelab::viewer {
namespace {

// S's path: the newest choice made on the caller's thread, whatever the chooser's thread is
// doing; the chooser's own answer to the same request is dropped, never handed out twice.
TEST(AutoChooser, TheNewestChoiceMadeHereIsThePredictionAndIsHandedOutOnce) {
    const Scene scene = builtinScene();
    const choice::CostModel& cost = choice::costModelShipped("egl");
    AutoChooser chooser(cost);
    RenderSettings settings;
    Frame newest;
    const std::uint64_t last = askForCameras(
        chooser, scene, settings, {{0.0, 1.0, 9.0}, {0.0, 1.0, 6.0}, {0.0, 1.0, 4.0}}, 4, newest);
    const AutoChoice made = chooser.chooseNewestHere();
    EXPECT_EQ(made.request, last);
    ASSERT_TRUE(made.error.empty()) << made.error;
    EXPECT_EQ(made.decision.mix(), choice::predictDrawings(scene, newest, 4, cost).mix());
    // Whatever the chooser's thread finishes later is older or the same request: dropped.
    chooser.request(scene, newest, 4);
    const AutoChoice again = chooser.chooseNewestHere();
    EXPECT_EQ(again.request, last + 1);
    // Give the chooser's thread time to finish the request it may have started (the sphere's
    // prediction takes tens of ms): its answer must not come out after the caller's.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_FALSE(chooser.take().has_value());
}

} // namespace
} // namespace shadelab::viewer
