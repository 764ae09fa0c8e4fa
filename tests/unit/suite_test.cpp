// A suite's parts that need no GL (app/suite/): the suite file and its expansion into named
// cases, the case-list hash, the expectations (baseline, skips, flakes), results.csv read back,
// and the CSV underneath. The runs themselves, with workers, are tests/suite/suite_test.sh's.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "suite/attachments.h"
#include "suite/case_runner.h"
#include "suite/expectations.h"
#include "suite/junit.h"
#include "suite/report_html.h"
#include "suite/results.h"
#include "suite/shards.h"
#include "suite/suite_file.h"
#include "support/error_message.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A folder of its own per test, removed after.
class SuiteFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("shadelab-suite-test-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "models" / "a");
        fs::create_directories(dir_ / "models" / "b");
        for (const char* name :
             {"models/a/box.gltf", "models/b/box.gltf", "models/ball.gltf", "models/cone.gltf"})
            std::ofstream(dir_ / name) << "{}";
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    // The Error's message of loading `text` as suite.toml ("" if it loads).
    std::string errorOf(const std::string& text) {
        return test::errorMessageOf([&] { loadSuite(write("suite.toml", text)); });
    }
    static std::vector<std::string> names(const Suite& suite) {
        std::vector<std::string> list;
        for (const SuiteCase& c : suite.cases)
            list.push_back(c.name);
        return list;
    }
    fs::path dir_;
};

TEST_F(SuiteFile, CasesExpandInFileOrderAndThenModesBackendsSizesCameras) {
    const Suite suite = loadSuite(write("suite.toml", R"(
name = "mine"
[defaults]
modes = ["phong", "flat"]
sizes = ["64x48", "32x24"]
cameras = ["default", "side"]
[cameras.side]
view_direction = [1, 0, 0]
[[models]]
procedural = "sphere:8"
[[models]]
path = "models/c*.gltf"
modes = ["gouraud"]
sizes = ["16x16"]
)"));
    EXPECT_EQ(suite.name, "mine");
    EXPECT_EQ(names(suite), (std::vector<std::string>{
                                "sphere-8/phong/egl/64x48/default", "sphere-8/phong/egl/64x48/side",
                                "sphere-8/phong/egl/32x24/default", "sphere-8/phong/egl/32x24/side",
                                "sphere-8/flat/egl/64x48/default", "sphere-8/flat/egl/64x48/side",
                                "sphere-8/flat/egl/32x24/default", "sphere-8/flat/egl/32x24/side",
                                "cone/gouraud/egl/16x16/default", "cone/gouraud/egl/16x16/side"}));
    const SuiteCase& side = suite.cases[1];
    ASSERT_TRUE(side.camera.viewDirection);
    EXPECT_EQ(*side.camera.viewDirection, dvec3(1, 0, 0));
    EXPECT_EQ(side.width, 64);
    EXPECT_EQ(side.against, "cpu");
    const SuiteCase& cone = suite.cases[8];
    EXPECT_EQ(cone.file, "models/cone.gltf"); // relative to the suite file
    EXPECT_EQ(cone.path, (dir_ / "models/cone.gltf").string());
    EXPECT_EQ(cone.settings().mode, ShadingMode::Gouraud);
    EXPECT_FALSE(cone.settings().viewDirection);
}

// The shading's keys (issue 42): precisions, normals, interpolations, lights and a driver
// expand like the others, the last fastest, each a part of the name where it is not the
// default; the case renders with them and its compare command says them.
TEST_F(SuiteFile, ShadingKeysExpandAndAreNamedWhereNotTheDefault) {
    const Suite suite = loadSuite(write("suite.toml", R"(
[defaults]
modes = ["phong"]
sizes = ["8x8"]
backends = ["egl:softpipe"]
precisions = ["highp", "mediump"]
normals = ["averaged"]
interpolations = ["screen", "perspective"]
lights = [1, 4]
[[models]]
procedural = "sphere:8"
)"));
    EXPECT_EQ(names(suite), (std::vector<std::string>{
                                "sphere-8/phong/egl-softpipe/8x8/default/averaged/screen",
                                "sphere-8/phong/egl-softpipe/8x8/default/averaged/screen/lights-4",
                                "sphere-8/phong/egl-softpipe/8x8/default/averaged",
                                "sphere-8/phong/egl-softpipe/8x8/default/averaged/lights-4",
                                "sphere-8/phong/egl-softpipe/8x8/default/mediump/averaged/screen",
                                "sphere-8/phong/egl-softpipe/8x8/default/mediump/averaged/screen/"
                                "lights-4",
                                "sphere-8/phong/egl-softpipe/8x8/default/mediump/averaged",
                                "sphere-8/phong/egl-softpipe/8x8/default/mediump/averaged/"
                                "lights-4"}));
    const SuiteCase& c = suite.cases[5];
    EXPECT_EQ(c.backend, "egl:softpipe");
    const RenderSettings settings = c.settings();
    EXPECT_EQ(settings.precision, Precision::Mediump);
    EXPECT_EQ(settings.normals, NormalSource::Averaged);
    EXPECT_EQ(settings.interpolation, Interpolation::Screen);
    EXPECT_EQ(settings.lights, 4);
    const std::vector<std::string> words = c.compareCommand();
    for (const std::vector<std::string>& pair : {std::vector<std::string>{"--precision", "mediump"},
                                                 {"--normals", "averaged"},
                                                 {"--interpolation", "screen"},
                                                 {"--lights", "4"},
                                                 {"--backend", "egl:softpipe"}})
        EXPECT_NE(std::search(words.begin(), words.end(), pair.begin(), pair.end()), words.end())
            << pair[0];
    // A worker's request carries them; a case at the defaults writes none of them, so a suite
    // without these keys keeps its case-list hash.
    SuiteCase back;
    from_json(json(c), back);
    EXPECT_EQ(back.precision, Precision::Mediump);
    EXPECT_EQ(back.lights, 4);
    EXPECT_FALSE(json(SuiteCase{}).contains("precision"));
    EXPECT_FALSE(json(SuiteCase{}).contains("lights"));
    // Refused in one line: an unknown name, a light count out of range.
    EXPECT_NE(errorOf("[defaults]\nprecisions = [\"lowp\"]\n[[models]]\nprocedural = \"cube\"\n")
                  .find("'lowp' is not one of highp or mediump"),
              std::string::npos);
    EXPECT_NE(errorOf("[defaults]\nlights = [0]\n[[models]]\nprocedural = \"cube\"\n")
                  .find("a light count is a whole number from 1 to 16"),
              std::string::npos);
}

TEST_F(SuiteFile, TheSameFileGivesTheSameCasesAndHashAndAnyChangeAnotherHash) {
    const std::string text =
        "[[models]]\nprocedural = \"torus:8\"\n[[models]]\npath = \"models/*.gltf\"\n";
    const Suite first = loadSuite(write("suite.toml", text));
    const Suite second = loadSuite(write("suite.toml", text));
    EXPECT_EQ(names(first), names(second));
    EXPECT_EQ(first.hash, second.hash);
    EXPECT_EQ(first.hash.size(), 16u);
    EXPECT_EQ(first.cases.size(), 3u * 3u); // torus, ball and cone; three modes
    // A threshold, a size or a mode changes the hash; so does the order of the models.
    EXPECT_NE(loadSuite(write("suite.toml", text + "thresholds = { fail = 0.01 }\n")).hash,
              first.hash);
    EXPECT_NE(loadSuite(write("suite.toml", "[defaults]\nsizes = [\"97x72\"]\n" + text)).hash,
              first.hash);
    EXPECT_NE(
        loadSuite(
            write("suite.toml",
                  "[[models]]\npath = \"models/*.gltf\"\n[[models]]\nprocedural = \"torus:8\"\n"))
            .hash,
        first.hash);
    // Where the suite lives does not: shards check out the same suite elsewhere.
    fs::create_directories(dir_ / "elsewhere" / "models");
    for (const char* name : {"ball.gltf", "cone.gltf"})
        fs::copy_file(dir_ / "models" / name, dir_ / "elsewhere/models" / name);
    const Suite moved = loadSuite(write("elsewhere/suite.toml", text));
    EXPECT_NE(moved.cases[3].path, first.cases[3].path);
    EXPECT_EQ(moved.hash, first.hash);
}

TEST_F(SuiteFile, FilesOfOneStemTakeTheirFoldersNamesAndAProceduralTwinPushesTheFileAside) {
    std::ofstream(dir_ / "models/cube.gltf") << "{}";
    const Suite suite = loadSuite(write("suite.toml", R"(
[defaults]
modes = ["flat"]
[[models]]
path = "models/*/box.gltf"
[[models]]
path = "models/ball.gltf"
[[models]]
procedural = "cube"
[[models]]
path = "models/cube.gltf"
[[models]]
path = "models/cone.gltf"
name = "pointy"
)"));
    EXPECT_EQ(names(suite),
              (std::vector<std::string>{
                  "a.box/flat/egl/96x72/default", "b.box/flat/egl/96x72/default",
                  "ball/flat/egl/96x72/default", "cube/flat/egl/96x72/default",
                  "models.cube/flat/egl/96x72/default", "pointy/flat/egl/96x72/default"}));
}

TEST_F(SuiteFile, TomlAndJsonWithTheSameKeysAreTheSameSuite) {
    const Suite toml = loadSuite(write("suite.toml", R"(
[defaults]
backends = ["egl", "osmesa"]
thresholds = { fail = "2/255", hardfail = "inf" }
[cameras.top]
eye = [0, 5, 0.1]
fov = 30
[[models]]
procedural = "plane:4"
cameras = ["top"]
)"));
    const Suite fromJson = loadSuite(write("suite.json", R"({
  "defaults": {"backends": ["egl", "osmesa"], "thresholds": {"fail": "2/255", "hardfail": "inf"}},
  "cameras": {"top": {"eye": [0, 5, 0.1], "fov": 30}},
  "models": [{"procedural": "plane:4", "cameras": ["top"]}]
})"));
    EXPECT_EQ(names(toml), names(fromJson));
    EXPECT_EQ(toml.hash, fromJson.hash);
    ASSERT_EQ(toml.cases.size(), 6u);
    EXPECT_EQ(toml.cases[1].name, "plane-4/flat/osmesa/96x72/top");
    EXPECT_DOUBLE_EQ(toml.cases[0].thresholds.fail, 2.0 / 255.0);
    EXPECT_EQ(toml.cases[0].thresholds.failPercent,
              rendererAgreementThresholds().failPercent); // the default kept
    EXPECT_TRUE(std::isinf(toml.cases[0].thresholds.hardFail));
}

TEST_F(SuiteFile, EachProblemIsOneLineNamingTheFileAndTheKey) {
    const std::string file = (dir_ / "suite.toml").string();
    const auto expectError = [&](const std::string& text, const std::string& expected) {
        const std::string error = errorOf(text);
        EXPECT_NE(error.find(expected), std::string::npos) << "got: " << error;
        EXPECT_EQ(error.rfind(file, 0), 0u) << "does not begin with the file: " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    };
    const std::string model = "[[models]]\nprocedural = \"sphere:8\"\n";
    expectError("[defaults]\nmodez = [\"flat\"]\n" + model,
                "defaults: unknown key 'modez'; did you mean 'modes'?");
    expectError("nmae = \"x\"\n" + model, "unknown key 'nmae'; did you mean 'name'?");
    expectError("[defaults]\nmodes = [\"flat\", \"flat\"]\n" + model,
                "defaults.modes: 'flat' is listed twice");
    expectError("[defaults]\nmodes = [\"phnog\"]\n" + model,
                "'phnog' is not one of flat, gouraud or phong; did you mean 'phong'?");
    expectError("[defaults]\nbackends = [\"elg\"]\n" + model, "did you mean 'egl'?");
    expectError("[defaults]\nsizes = [\"96x\"]\n" + model,
                "defaults.sizes: '96x' is not WIDTHxHEIGHT");
    expectError("[defaults]\nsizes = [\"99999x99999\"]\n" + model, "defaults.sizes");
    expectError("[defaults]\ncameras = [\"sied\"]\n[cameras.side]\nup = [0, 0, 1]\n" + model,
                "defaults.cameras: no camera 'sied' in [cameras]; did you mean 'side'?");
    expectError("[defaults]\nagainst = \"egl\"\n" + model, "backend egl is compared with itself");
    expectError("[defaults]\nthresholds = { fail = -1 }\n" + model, "defaults.thresholds.fail");
    expectError("[defaults]\nthresholds = { failpercnt = 1 }\n" + model,
                "did you mean 'failpercent'?");
    expectError("[[models]]\npath = \"models/*.obj\"\n",
                "models[0].path: 'models/*.obj' matches no file");
    expectError("[[models]]\npath = \"models/*.gltf\"\nname = \"all\"\n",
                "models[0].name: 'models/*.gltf' matches 2 files");
    expectError("[[models]]\nprocedural = \"sphere:x\"\n", "models[0].procedural");
    expectError("[[models]]\nname = \"x\"\n", "models[0]: give a path or a procedural spec");
    expectError(model + model, "two models are named 'sphere-8'");
    expectError("name = \"x\"\n", "models: expected one or more [[models]]");
    expectError("[cameras.side]\neye = [1, 2]\n" + model,
                "cameras.side.eye: expected three finite numbers");
    expectError("[cameras.side]\ngltf_camera = 0\nfov = 20\n" + model,
                "gltf_camera takes the file's camera whole");
    expectError("[defaults\n", file + ":1:"); // toml++'s line and column
    {
        // Lists that multiply past a million cases are refused before anything is expanded.
        std::string sizes = "[defaults]\nsizes = [";
        for (int w = 1; w <= 1100; ++w)
            sizes += fmt::format("\"{}x1\",", w);
        sizes += "]\ncameras = [";
        for (int c = 0; c < 400; ++c)
            sizes += fmt::format("\"c{}\",", c);
        sizes += "]\n";
        for (int c = 0; c < 400; ++c)
            sizes += fmt::format("[cameras.c{}]\nup = [0, 0, 1]\n", c);
        expectError(sizes + model, "models[0]: the suite expands to more than 1000000 cases");
    }
    try {
        loadSuite(write("suite.yaml", "models: []"));
        ADD_FAILURE() << "a .yaml suite was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a suite file is .toml or .json"), std::string::npos)
            << e.what();
    }
    try {
        loadSuite(dir_ / "missing.toml");
        ADD_FAILURE() << "a missing suite was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.toml"), std::string::npos) << e.what();
    }
}

TEST_F(SuiteFile, ACaseIsTheCompareCommandItRuns) {
    const Suite suite = loadSuite(write("suite.toml", R"(
[defaults]
modes = ["gouraud"]
[cameras.side]
view_direction = [1, -0.5, 0.25]
up = [0, 0, 1]
[[models]]
path = "models/ball.gltf"
cameras = ["side"]
thresholds = { fail = "1/255", failpercent = 0.5 }
[[models]]
procedural = "teapot:4"
against = "golden"
)"));
    ASSERT_EQ(suite.cases.size(), 2u);
    EXPECT_EQ(suite.cases[0].compareCommand(),
              (std::vector<std::string>{"compare",
                                        (dir_ / "models/ball.gltf").string(),
                                        "--mode",
                                        "gouraud",
                                        "--backend",
                                        "egl",
                                        "--against",
                                        "cpu",
                                        "--size",
                                        "96x72",
                                        "--view-direction",
                                        "1,-0.5,0.25",
                                        "--up",
                                        "0,0,1",
                                        "--fail",
                                        "0.00392156862745098",
                                        "--failpercent",
                                        "0.5",
                                        "--hardfail",
                                        "inf",
                                        "--warn",
                                        "0.00196078431372549",
                                        "--warnpercent",
                                        "1",
                                        "--hardwarn",
                                        "inf"}));
    // Against its golden: no one command does that.
    EXPECT_TRUE(suite.cases[1].compareCommand().empty());
    EXPECT_EQ(suite.goldenFor(suite.cases[1]),
              dir_ / "goldens/teapot-4/gouraud/egl/96x72/default.png");
    // The case travels to the worker as JSON and comes back equal.
    const SuiteCase back = json(suite.cases[0]).get<SuiteCase>();
    EXPECT_EQ(json(back), json(suite.cases[0]));
    EXPECT_EQ(back.compareCommand(), suite.cases[0].compareCommand());
}

TEST(SuiteExpectations, TheBaselineSkipsAndFlakesDecideTheStatusAsDeqpRunnerDoes) {
    Expectations e;
    e.baseline = {{"known/fail", "fail"}, {"known/crash", "crash"}};
    e.flakes = PatternList({{"wobbly", 1}}, "flakes.txt", "--flakes flakes.txt");
    e.skips = PatternList({{"/flat/", 1}}, "skips.txt", "--skips skips.txt");
    EXPECT_EQ(e.statusOf("new/case", "pass"), "pass");
    EXPECT_EQ(e.statusOf("new/case", "warn"), "warn");
    EXPECT_EQ(e.statusOf("new/case", "fail"), "fail");
    EXPECT_EQ(e.statusOf("known/fail", "fail"), "expected-fail");
    EXPECT_EQ(e.statusOf("known/fail", "pass"), "unexpected-pass");
    EXPECT_EQ(e.statusOf("known/fail", "crash"),
              "crash"); // a failure other than the known one is new
    EXPECT_EQ(e.statusOf("known/crash", "crash"), "expected-fail");
    EXPECT_EQ(e.statusOf("a/wobbly/case", "timeout"), "flake");
    EXPECT_EQ(e.statusOf("a/wobbly/case", "pass"), "pass");
    EXPECT_TRUE(e.skipped("sphere/flat/egl/96x72/default"));
    EXPECT_FALSE(e.skipped("sphere/phong/egl/96x72/default"));
    for (const char* status : {"fail", "crash", "timeout", "unexpected-pass"})
        EXPECT_TRUE(failsTheRun(status)) << status;
    for (const char* status : {"pass", "warn", "skip", "expected-fail", "flake"})
        EXPECT_FALSE(failsTheRun(status)) << status;
}

TEST(SuiteWorkerProtocol, AnOutcomeReadsBackAsWrittenAndAnUnknownVerdictIsNoPass) {
    CaseOutcome outcome;
    outcome.name = "sphere/phong/egl/64x48/default";
    outcome.status = "fail";
    CompareResult c;
    c.width = 64;
    c.height = 48;
    c.maxError = 3;
    c.verdict = CompareVerdict::Fail;
    outcome.comparison = c;
    nlohmann::json j = toJson(outcome);
    const CaseOutcome back = outcomeFrom(j);
    ASSERT_TRUE(back.comparison);
    EXPECT_EQ(back.comparison->verdict, CompareVerdict::Fail);
    EXPECT_EQ(back.status, "fail");
    // A verdict the runner does not know was read as a pass; it is now a malformed outcome.
    j["comparison"]["verdict"] = "FAIL!";
    try {
        outcomeFrom(j);
        ADD_FAILURE() << "an unknown verdict was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a comparison of verdict 'FAIL!'"), std::string::npos)
            << e.what();
    }
}

TEST(SuitePatterns, RE2MatchesInLinearTimeWhatABacktrackingEngineCannot) {
    // Each of these hangs or overflows the stack of std::regex on a 30-letter name.
    const std::string deep = std::string(20000, '(') + "zq" + std::string(20000, ')');
    const PatternList patterns({{"(.|.)*Z", 1},
                                {"(a*)*b", 2},
                                {deep, 3},
                                {std::string(100000, 'q'), 4},
                                {"^sphere/(?i)PHONG/", 5}},
                               "p.txt", "--skips p.txt");
    const std::string name(30000, 'a');
    EXPECT_FALSE(patterns.matches(name));
    EXPECT_TRUE(patterns.matches(name + "b"));
    EXPECT_TRUE(patterns.matches("xxZ"));
    EXPECT_TRUE(patterns.matches("..zq.."));
    EXPECT_TRUE(
        patterns.matches("sphere/phong/egl/96x72/default")); // a flag stays in its own pattern
    EXPECT_FALSE(PatternList({{"(?i)X", 1}, {"Y", 2}}, "p.txt", "p")
                     .matches("y")); // ... and does not reach the next
    // \Q without \E quotes to the end of its own pattern, not into the next one.
    const PatternList quoted({{"\\Qa+b", 1}, {"^c", 2}}, "q.txt", "q");
    EXPECT_TRUE(quoted.matches("xa+by"));
    EXPECT_TRUE(quoted.matches("cat"));
    EXPECT_FALSE(quoted.matches("aab"));
    try {
        PatternList({{"ok", 1}, {std::string("a\0(", 3), 2}}, "n.txt", "n");
        ADD_FAILURE() << "a broken pattern was taken";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("n.txt:2: 'a\u2400(' is not a regular expression"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(SuiteFile, ExpectationFilesAreReadAndTheirMistakesNamedByLine) {
    const Expectations e = loadExpectations(
        write("baseline.csv", resultsHeader() + "a/b,fail\n# a comment\nc/d,timeout,more,fields\n"),
        write("skips.txt", "# comment\n\n/flat/\n"), write("flakes.txt", "^torus"));
    EXPECT_EQ(e.baseline,
              (std::map<std::string, std::string>{{"a/b", "fail"}, {"c/d", "timeout"}}));
    ASSERT_EQ(e.skips.size(), 1u);
    EXPECT_EQ(e.skips.lines()[0].line, 3u);
    EXPECT_TRUE(e.statusOf("torus/phong", "fail") == "flake");
    const auto errorOf = [&](const std::optional<fs::path>& baseline,
                             const std::optional<fs::path>& skips) -> std::string {
        return test::errorMessageOf([&] { loadExpectations(baseline, skips, std::nullopt); });
    };
    EXPECT_NE(errorOf(write("pass.csv", "a/b,pass\n"), std::nullopt)
                  .find("pass.csv:1: a/b: a baseline lists what is known to fail"),
              std::string::npos);
    EXPECT_NE(errorOf(write("short.csv", "a/b\n"), std::nullopt)
                  .find("short.csv:1: expected 'case,status'"),
              std::string::npos);
    // Lines, not records: a quoted detail may hold a line break.
    EXPECT_NE(errorOf(write("lines.csv", "case,status,detail\na/b,fail,\"two\nlines\"\nc/d,pass\n"),
                      std::nullopt)
                  .find("lines.csv:4: c/d"),
              std::string::npos);
    EXPECT_NE(errorOf(std::nullopt, write("bad.txt", "ok\n(\n"))
                  .find("bad.txt:2: '(' is not a regular expression"),
              std::string::npos);
}

TEST_F(SuiteFile, ResultsReadBackAsWrittenAndALineCutShortIsNoResult) {
    Provenance p{.version = "0.1.0",
                 .commit = "abc, modified",
                 .date = "2026-12-22T00:00:00Z",
                 .commandLine = "shadelab suite run 'my suite.toml' --out x",
                 .machine = "CPU, with a comma",
                 .drivers = {}};
    CompareResult c;
    c.width = 96;
    c.height = 72;
    c.maxError = 3;
    c.meanError = 0.125;
    c.rmse = 0.5;
    c.psnr = kInfinity;
    c.failingPixels = 7;
    c.warningPixels = 9;
    c.coveredOnlyInA = 1;
    c.coveredOnlyInB = 0;
    const ResultRow failed{.name = "teapot/phong/egl/96x72/default",
                           .status = "fail",
                           .expected = "",
                           .comparison = c,
                           .seconds = 0.25,
                           .detail = "max error 3 / 255, \"quoted\"\nand a second line",
                           .heatmap = "heatmaps/teapot/phong/egl/96x72/default.png",
                           .driver = "egl: Mesa, llvmpipe"};
    const ResultRow skipped{.name = "cube/flat/egl/96x72/default",
                            .status = "skip",
                            .expected = "",
                            .comparison = std::nullopt,
                            .seconds = 0.0,
                            .detail = "",
                            .heatmap = "",
                            .driver = ""};
    const std::string text = resultsHeader() + resultLine(failed, p) + resultLine(skipped, p);
    const ResultsFile whole = readResults(write("results.csv", text));
    ASSERT_EQ(whole.rows.size(), 2u);
    EXPECT_EQ(whole.completeBytes, text.size());
    EXPECT_EQ(resultLine(whole.rows[0], *whole.provenance[0]),
              resultLine(failed, p)); // read back, written again: the same
    EXPECT_EQ(resultLine(whole.rows[1], *whole.provenance[1]), resultLine(skipped, p));
    EXPECT_EQ(whole.rows[0].detail, failed.detail);
    EXPECT_EQ(whole.provenance[0]->machine, "CPU, with a comma");
    EXPECT_NEAR(whole.rows[0].comparison->failingPercent(), c.failingPercent(), 1e-12);
    // A write cut short: the second row without its end.
    const std::string cut = text.substr(0, text.size() - 5);
    const ResultsFile partial = readResults(write("results.csv", cut));
    ASSERT_EQ(partial.rows.size(), 1u);
    EXPECT_EQ(partial.completeBytes, (resultsHeader() + resultLine(failed, p)).size());
    // Not a results file.
    EXPECT_THROW(readResults(write("other.csv", "a,b\n1,2\n")), Error);
    EXPECT_THROW(
        readResults(write("bad.csv", resultsHeader() + "x,finished" + std::string(20, ',') + "\n")),
        Error);
}

TEST(SuiteShards, EveryNthOfAFixedShuffleIsDisjointCoversAndBalances) {
    for (const std::size_t cases : {0u, 1u, 7u, 132u, 1000u}) {
        for (const int n : {1, 2, 3, 4, 7}) {
            std::vector<int> owner(cases, 0);
            for (int k = 1; k <= n; ++k) {
                const std::vector<std::size_t> mine = shardByHash(cases, {k, n});
                EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
                EXPECT_EQ(mine, shardByHash(cases, {k, n})); // the same on every call
                // Sizes differ by one at most.
                EXPECT_LE(mine.size(), cases / static_cast<std::size_t>(n) + 1);
                EXPECT_GE(mine.size(), cases / static_cast<std::size_t>(n));
                for (const std::size_t i : mine)
                    ++owner[i];
            }
            EXPECT_TRUE(std::all_of(owner.begin(), owner.end(), [](int o) { return o == 1; }))
                << cases << " cases, " << n << " shards";
        }
    }
    // A shuffle, not a stripe: shard 1 of 4 is not every fourth case from the first, and its
    // cases spread over the whole list.
    const std::vector<std::size_t> first = shardByHash(132, {1, 4});
    std::vector<std::size_t> stripe;
    for (std::size_t i = 0; i < 132; i += 4)
        stripe.push_back(i);
    EXPECT_NE(first, stripe);
    EXPECT_LT(first.front(), 20u);
    EXPECT_GT(first.back(), 112u);
    // The whole suite as one shard.
    EXPECT_EQ(shardByHash(5, {1, 1}), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(SuiteShards, DurationsAreDealtLongestFirstToTheLeastLoadedShard) {
    std::vector<SuiteCase> cases(6);
    for (std::size_t i = 0; i < cases.size(); ++i)
        cases[i].name = fmt::format("c{}", i);
    // 5, 4, 3, 3, 2 and one unknown (the median of those known, 3): LPT over two shards deals
    // 5 (c1) and 4 (c3), then 3 (c2) to the 4, 3 (c4) to the 5, 3 (c5) to the 7, 2 (c0) to the
    // 8: {c0, c1, c4} = 10 and {c2, c3, c5} = 10.
    const std::map<std::string, double> durations{
        {"c0", 2}, {"c1", 5}, {"c2", 3}, {"c3", 4}, {"c4", 3}};
    const auto a = shardByDuration(cases, durations, {1, 2});
    const auto b = shardByDuration(cases, durations, {2, 2});
    const auto sum = [&](const std::vector<std::size_t>& shard) {
        double total = 0;
        for (std::size_t i : shard)
            total += durations.contains(cases[i].name) ? durations.at(cases[i].name) : 3.0;
        return total;
    };
    EXPECT_EQ(a.size() + b.size(), cases.size());
    EXPECT_DOUBLE_EQ(sum(a), 10.0);
    EXPECT_DOUBLE_EQ(sum(b), 10.0);
    EXPECT_EQ(a, (std::vector<std::size_t>{0, 1, 4}));
    // A hash split of the same six cases cannot promise that.
    EXPECT_EQ(shardByDuration(cases, {}, {1, 3}).size(),
              2u); // no durations: all equal, dealt round
}

TEST(SuiteShards, AShardIsKOfNFromOne) {
    EXPECT_EQ(parseShard("2/4", "--shard").index, 2);
    EXPECT_EQ(parseShard("2/4", "--shard").count, 4);
    EXPECT_EQ(parseShard("1/1", "--shard").text(), "1/1");
    for (const char* bad : {"0/4", "5/4", "2", "2/", "/4", "a/4", "2/4/8", "-1/4", "1/0", ""}) {
        try {
            parseShard(bad, "--shard");
            ADD_FAILURE() << bad;
        } catch (const Error& e) {
            EXPECT_NE(
                std::string(e.what()).find("--shard '" + std::string(bad) + "': expected K/N"),
                std::string::npos)
                << e.what();
        }
    }
}

TEST(Csv, QuotesWhatNeedsItAndReadsItBack) {
    EXPECT_EQ(csvField("plain"), "plain");
    EXPECT_EQ(csvField("a,b"), "\"a,b\"");
    EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
    const std::string text =
        csvLine({"a", "b,c", "d\"e", "line\nbreak", ""}) + "x,y\r\n" + "last,unfinished";
    CsvReader reader(text, 8, "t.csv");
    std::vector<std::vector<std::string>> records;
    std::vector<std::size_t> lines;
    std::vector<bool> complete;
    while (reader.next()) {
        records.push_back(reader.fields());
        lines.push_back(reader.line());
        complete.push_back(reader.complete());
    }
    EXPECT_EQ(lines, (std::vector<std::size_t>{1, 3, 4})); // the first record holds a line break
    EXPECT_EQ(complete, (std::vector<bool>{true, true, false}));
    ASSERT_EQ(records.size(), 3u);
    EXPECT_EQ(records[0], (std::vector<std::string>{"a", "b,c", "d\"e", "line\nbreak", ""}));
    EXPECT_EQ(records[1], (std::vector<std::string>{"x", "y"}));
    EXPECT_EQ(records[2], (std::vector<std::string>{"last", "unfinished"}));
    EXPECT_EQ(reader.completeBytes(), text.size() - std::string("last,unfinished").size());
}

// JUnit's text (suite/junit.h): XML's five characters escaped, UTF-8 kept, what XML 1.0
// cannot hold as \xNN: control bytes, stray, overlong and surrogate sequences.
TEST(Junit, TextIsEscapedAndOnlyValidUtf8Kept) {
    EXPECT_EQ(xmlEscaped("a<&\">'b"), "a&lt;&amp;&quot;&gt;&apos;b");
    EXPECT_EQ(xmlEscaped("tab\tline\n"), "tab&#9;line&#10;");
    EXPECT_EQ(xmlEscaped("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac"); // é €
    EXPECT_EQ(xmlEscaped("\x01\x1b[31m"), "\\x01\\x1b[31m");
    EXPECT_EQ(xmlEscaped("\xff"), "\\xff");
    EXPECT_EQ(xmlEscaped("\xc0\x80"), "\\xc0\\x80");          // overlong NUL
    EXPECT_EQ(xmlEscaped("\xed\xa0\x80"), "\\xed\\xa0\\x80"); // a surrogate
    EXPECT_EQ(xmlEscaped("\xe2\x82"), "\\xe2\\x82");          // cut short
}

TEST(Junit, EachStatusIsWrittenAsCiSystemsShowIt) {
    std::vector<ResultRow> rows;
    for (const char* status : {"pass", "fail", "crash", "skip", "flake"}) {
        ResultRow row;
        row.name = fmt::format("m/{}/egl/8x8/default", status);
        row.status = status;
        row.detail = status;
        rows.push_back(row);
    }
    rows[1].heatmap = "heatmaps/m/fail/egl/8x8/default.png";
    Provenance provenance;
    provenance.date = "2026-12-24T12:00:00Z";
    JunitOptions named;
    named.suiteName = "s";
    const std::string xml = junitXml(rows, provenance, named);
    EXPECT_NE(xml.find(R"(tests="5" failures="1" errors="1" skipped="1")"), std::string::npos)
        << xml;
    EXPECT_NE(xml.find(R"(timestamp="2026-12-24T12:00:00")"), std::string::npos) << xml;
    EXPECT_NE(xml.find(R"(<testcase classname="m" name="pass/egl/8x8/default" time="0.000"/>)"),
              std::string::npos)
        << xml;
    EXPECT_NE(xml.find(R"(<failure type="fail" message="fail">fail</failure>)"), std::string::npos);
    EXPECT_NE(xml.find("[[ATTACHMENT|heatmaps/m/fail/egl/8x8/default.png]]"), std::string::npos);
    EXPECT_NE(xml.find(R"(<error type="crash")"), std::string::npos);
    EXPECT_NE(xml.find(R"(<skipped type="skip")"), std::string::npos);
    EXPECT_NE(xml.find(R"(<flakyFailure type="flake")"), std::string::npos);
    // --limit 0: no failing testcase, both counted as not listed.
    JunitOptions limited;
    limited.limit = 0;
    const std::string none = junitXml(rows, provenance, limited);
    EXPECT_NE(none.find(R"(tests="3" failures="0" errors="0" skipped="1")"), std::string::npos)
        << none;
    EXPECT_NE(none.find(R"(<property name="failures_not_listed" value="2"/>)"), std::string::npos);
}

// report.html's markup (the browser's view is tests/suite/report_test.sh's).
TEST(HtmlReport, FailingCasesGetTheirPicturesAndCommandsAndStrangersTextIsEscaped) {
    std::vector<ResultRow> rows(3);
    rows[0].name = "m/phong/egl/8x8/default";
    rows[0].status = "pass";
    rows[1].name = "m/flat/egl/8x8/default";
    rows[1].status = "fail";
    rows[1].heatmap = heatmapFile(rows[1].name);
    rows[1].detail = "<script>alert(1)</script>";
    rows[2].name = "n/flat/egl/8x8/default";
    rows[2].status = "crash";
    rows[2].detail = "worker crashed" + logNote(logFile(rows[2].name));
    Provenance provenance;
    provenance.machine = "a \"machine\" & more";
    HtmlReportOptions options;
    options.suiteName = "s<1>";
    options.suiteFile = "suites/s.toml";
    options.linkPrefix = "../run/";
    options.nonce = "abc";
    // Every picture kept but the expected image.
    options.kept = [](const std::string& file) { return file.rfind("expected/", 0) != 0; };
    options.compareCommand = [](const std::string& name) {
        return name == "m/flat/egl/8x8/default" ? std::string("shadelab compare m.gltf") : "";
    };
    const std::string html = htmlReport(rows, provenance, options);
    const auto has = [&](const std::string& text) { return html.find(text) != std::string::npos; };
    EXPECT_TRUE(has("<title>shadelab suite s&lt;1&gt;: 1 pass, 1 fail, 1 crash</title>"));
    EXPECT_TRUE(has("script-src 'nonce-abc'")) << "the policy runs only the page's own script";
    EXPECT_TRUE(has("<script nonce=\"abc\">"));
    EXPECT_FALSE(has("<script>alert(1)")) << "a detail's markup is text";
    EXPECT_TRUE(has("&lt;script&gt;alert(1)&lt;/script&gt;"));
    EXPECT_TRUE(has("a &quot;machine&quot; &amp; more"));
    EXPECT_TRUE(has(R"(<p class="verdict fails">2 unexpected</p>)"));
    // The failing case: its result and heat map linked from the report's folder, its expected
    // image said to be missing, its commands.
    EXPECT_TRUE(has(R"(src="../run/actual/m/flat/egl/8x8/default.png")"));
    EXPECT_TRUE(has(R"(src="../run/heatmaps/m/flat/egl/8x8/default.png")"));
    EXPECT_FALSE(has(R"(src="../run/expected/)"));
    EXPECT_TRUE(has("expected/m/flat/egl/8x8/default.png: not kept with the run"));
    EXPECT_TRUE(has("shadelab compare m.gltf"));
    EXPECT_TRUE(
        has("shadelab suite run suites/s.toml --cases &apos;^m/flat/egl/8x8/default$&apos;"));
    // The crash: a section with its log, no pictures.
    EXPECT_TRUE(has(R"(<article class="failure" id="case-2")"));
    EXPECT_TRUE(has(R"(<a href="../run/logs/n/flat/egl/8x8/default.log">)"));
    // The passing case: a table row, no section.
    EXPECT_FALSE(has(R"(id="case-0")"));
    EXPECT_TRUE(
        has(R"(<tr data-status="pass" data-model="m" data-name="m/phong/egl/8x8/default")"));
    // Filters for the models and statuses there are.
    EXPECT_TRUE(has(R"(<option value="n">n</option>)"));
    EXPECT_TRUE(has(R"(<option value="crash">crash</option>)"));
    EXPECT_FALSE(has(R"(<option value="timeout">)"));
}

TEST(HtmlReport, APictureNameIsPercentEncodedAndEachNonceIsNew) {
    std::vector<ResultRow> rows(1);
    rows[0].name = "m+1/flat/egl/8x8/default";
    rows[0].status = "fail";
    rows[0].heatmap = heatmapFile(rows[0].name);
    HtmlReportOptions options;
    options.kept = [](const std::string&) { return true; };
    options.linkPrefix = "a dir/";
    const std::string html = htmlReport(rows, {}, options);
    EXPECT_NE(html.find(R"(src="a%20dir/heatmaps/m%2B1/flat/egl/8x8/default.png")"),
              std::string::npos);
    const auto nonceOf = [](const std::string& page) {
        const std::size_t at = page.find("'nonce-") + 7;
        return page.substr(at, page.find('\'', at) - at);
    };
    EXPECT_EQ(nonceOf(html).size(), 32u);
    EXPECT_NE(nonceOf(html), nonceOf(htmlReport(rows, {}, options)));
}

} // namespace
} // namespace shadelab::suite
