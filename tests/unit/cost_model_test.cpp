// --mode auto's cost model (choice/draw_work.h, choice/cost_model.h, bench/cost_fit.h,
// choice/cost_file.h): the counts a triangle gives the terms, the fit, and the file that
// `shadelab calibrate` writes and every command reads.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "bench/cost_fit.h"
#include "choice/cost_file.h"
#include "choice/cost_model.h"
#include "choice/draw_work.h"
#include "core/error.h"
#include "render/backend.h"
#include "support/test_gltf.h"

namespace shadelab {
namespace {

using choice::DrawWork;

// The counts by brute force: every pixel centre of the image tested against the triangle's
// edges, the cells holding one collected.
DrawWork bruteForce(dvec2 a, dvec2 b, dvec2 c, int width, int height) {
    const double area2 = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (area2 < 0.0) std::swap(b, c);
    const auto edge = [](dvec2 p, dvec2 q, dvec2 x) {
        return (q.x - p.x) * (x.y - p.y) - (q.y - p.y) * (x.x - p.x);
    };
    std::set<std::pair<int, int>> blocks, halves, tiles;
    DrawWork w;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const dvec2 centre(x + 0.5, y + 0.5);
            if (edge(a, b, centre) >= 0.0 && edge(b, c, centre) >= 0.0 &&
                edge(c, a, centre) >= 0.0) {
                w.pixels += 1.0;
                blocks.insert({x / 4, y / 4});
                halves.insert({x / 4, y / 2});
                tiles.insert({x / 64, y / 64});
            }
        }
    w.blocks = static_cast<double>(blocks.size());
    w.halves = static_cast<double>(halves.size());
    w.tiles = static_cast<double>(tiles.size());
    return w;
}

TEST(DrawWork, ATrianglesPixelsBlocksAndHalvesAreTheCentresInside) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> x(-20.0, 180.0), y(-20.0, 140.0);
    for (int i = 0; i < 200; ++i) {
        const dvec2 a(x(random), y(random)), b(x(random), y(random)), c(x(random), y(random));
        const DrawWork counted = choice::triangleWork(a, b, c, 160, 120);
        const DrawWork expected = bruteForce(a, b, c, 160, 120);
        const std::string what =
            fmt::format("({}, {}) ({}, {}) ({}, {})", a.x, a.y, b.x, b.y, c.x, c.y);
        // Exact: random corners put no pixel centre on an edge (GL's tie rule is not modelled),
        // and a convex triangle's covered columns in a band are one run.
        EXPECT_EQ(counted.pixels, expected.pixels) << what;
        EXPECT_EQ(counted.blocks, expected.blocks) << what;
        EXPECT_EQ(counted.halves, expected.halves) << what;
        EXPECT_GE(counted.overlapped, counted.blocks)
            << what; // a block with a centre is overlapped
        if (expected.pixels > 0.0) {
            EXPECT_EQ(counted.rasterised, 1.0) << what;
            EXPECT_EQ(counted.tiles, expected.tiles) << what;
        }
    }
}

TEST(DrawWork, ASliverCostsItsBlocksNotItsArea) {
    // The same area, 64 pixels: a square's half, and a sliver a quarter-pixel wide 512 tall.
    const DrawWork compact = choice::triangleWork({10, 10}, {21.3, 10}, {10, 21.3}, 640, 640);
    const DrawWork sliver = choice::triangleWork({100, 10}, {100.25, 10}, {100, 522}, 640, 640);
    EXPECT_NEAR(compact.pixels, 64.0, 8.0);
    EXPECT_NEAR(sliver.pixels, 64.0,
                64.0); // centres in a quarter-pixel strip: about a quarter of the rows
    EXPECT_LE(compact.blocks, 12.0); // a 12-pixel square's half over 4 x 4 block columns and rows
    EXPECT_GE(sliver.overlapped, 128.0); // every band of 4 of its 512 rows
    EXPECT_GT(sliver.overlapped, 10.0 * compact.overlapped);
    // Off screen: not set up at all.
    EXPECT_EQ(choice::triangleWork({-50, -50}, {-40, -50}, {-50, -40}, 640, 480).rasterised, 0.0);
    // A vertex just in front of the eye lands far outside: counted within the image, no overflow.
    // It covers the whole image: every pixel, block and tile of it.
    const DrawWork huge =
        choice::triangleWork({-1e300, -1e300}, {1e300, -1e300}, {0, 1e300}, 640, 480);
    EXPECT_EQ(huge.rasterised, 1.0);
    EXPECT_EQ(huge.pixels, 640.0 * 480.0);
    EXPECT_EQ(huge.blocks, 160.0 * 120.0);
    EXPECT_EQ(huge.halves, 160.0 * 240.0);
    EXPECT_EQ(huge.overlapped, 160.0 * 120.0);
    EXPECT_EQ(huge.tiles, 10.0 * 8.0);
}

TEST(CostFit, RecoversAKnownModelAndLeavesUnmeasuredTermsAtZero) {
    choice::CostModel known;
    known.ms[choice::termIndex(choice::SharedTerm::Frame)] = 0.05;
    known.ms[choice::termIndex(choice::SharedTerm::ImagePixel)] = 4e-7;
    known.ms[choice::termIndex(ShadingMode::Gouraud, choice::ModeTerm::Vertex)] = 8e-5;
    known.ms[choice::termIndex(ShadingMode::Gouraud, choice::ModeTerm::Block)] = 2e-5;
    known.ms[choice::termIndex(ShadingMode::Phong, choice::ModeTerm::Half)] = 5e-5;
    known.ms[choice::termIndex(choice::SharedTerm::Rasterised)] = 3e-5;
    std::mt19937 random(3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<bench::FitSample> samples;
    for (int i = 0; i < 60; ++i) {
        choice::DrawShape draw;
        draw.mode = i % 2 ? ShadingMode::Gouraud : ShadingMode::Phong;
        draw.work.draws = 1.0;
        draw.work.vertices = 1e5 * unit(random);
        draw.work.rasterised = 1e5 * unit(random);
        draw.work.blocks = 1e5 * unit(random);
        draw.work.halves = 1e5 * unit(random);
        choice::FrameWork frame;
        frame.imagePixels = 1e6 * (0.2 + unit(random));
        frame.draws = {draw};
        const choice::CostTerms counts = choice::termCounts(frame);
        samples.push_back({counts, known.of(counts)});
    }
    const choice::CostModel fitted = bench::fitCostTerms(samples);
    for (std::size_t t = 0; t < choice::kCostTerms; ++t) {
        EXPECT_GE(fitted.ms[t], 0.0) << choice::termName(t);
        // Terms the samples never exercise (flat, lights beyond one, textures) stay 0.
        EXPECT_NEAR(fitted.ms[t], known.ms[t], 1e-3 * known.ms[t] + 1e-9) << choice::termName(t);
    }
    EXPECT_THROW(bench::fitCostTerms({}), Error);
    EXPECT_THROW(bench::fitCostTerms({{samples[0].counts, 0.0}}), Error);
}

TEST(CostModel, TheShippedModelsPriceTheLecturesTrade) {
    for (const char* backend : {"egl", "osmesa", "cpu"}) {
        const choice::CostModel& m = choice::costModelShipped(backend);
        for (std::size_t t = 0; t < choice::kCostTerms; ++t)
            EXPECT_GE(m.ms[t], 0.0) << backend << " " << choice::termName(t);
        // A frame costs something, and a screenful of Phong's fragments more than Gouraud's.
        choice::DrawShape full;
        full.work = {1.0, 1000.0, 2000.0, 1000.0, 40.0, 30000.0, 60000.0, 30000.0, 480000.0};
        choice::DrawShape gouraud = full, phong = full;
        gouraud.mode = ShadingMode::Gouraud;
        phong.mode = ShadingMode::Phong;
        EXPECT_GT(m.drawMs(phong), m.drawMs(gouraud)) << backend;
        EXPECT_GT(m.frameMs({480000.0, {}}), 0.0) << backend;
    }
    EXPECT_THROW(choice::costModelShipped("exact"), Error);
}

// Sets an environment variable for a test's duration.
class ScopedVariable {
public:
    ScopedVariable(const char* name, const std::string& value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        setenv(name, value.c_str(), 1);
    }
    ~ScopedVariable() {
        if (old_)
            setenv(name_, old_->c_str(), 1);
        else
            unsetenv(name_);
    }

private:
    const char* name_;
    std::optional<std::string> old_;
};

choice::FittedModel fitted(const std::string& backend, const std::string& driver) {
    choice::FittedModel f;
    f.backend = backend;
    f.driver = driver;
    f.threads = choice::rasteriserThreads(backend);
    f.machine = "a machine";
    f.date = "2026-12-23T00:00:00Z";
    f.version = "0.1.0";
    f.cells = 3;
    for (std::size_t t = 0; t < choice::kCostTerms; ++t)
        f.model.ms[t] = 1e-6 * static_cast<double>(t + 1);
    return f;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

TEST(CostFile, ReadsBackWhatItWritesAndIsUsedOnlyForItsDriverAndThreads) {
    test::TempDir dir;
    const auto path = dir / "cost-model.json";
    writeText(path,
              choice::costFileText({fitted("egl", "llvmpipe A"), fitted("osmesa", "llvmpipe B")}));
    const std::vector<choice::FittedModel> back = choice::readCostFile(path);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[1].driver, "llvmpipe B");
    EXPECT_EQ(back[0].model.ms, fitted("egl", "").model.ms);

    const ScopedVariable named("SHADELAB_COST_MODEL", path.string());
    const choice::ChosenCostModel same = choice::chooseCostModel("egl", "llvmpipe A");
    EXPECT_EQ(same.warning, "");
    EXPECT_EQ(same.model.ms, fitted("egl", "").model.ms);
    EXPECT_NE(same.source.find(path.string()), std::string::npos) << same.source;
    // Another driver: named in a warning, and the shipped model decides.
    const choice::ChosenCostModel other = choice::chooseCostModel("egl", "llvmpipe C");
    EXPECT_NE(other.warning.find(path.string()), std::string::npos) << other.warning;
    EXPECT_NE(other.warning.find("llvmpipe A"), std::string::npos) << other.warning;
    EXPECT_EQ(other.model.ms, choice::costModelShipped("egl").ms);
    EXPECT_EQ(other.source, "shipped");
    {
        // Another rasteriser thread count, the same driver.
        const ScopedVariable threads("LP_NUM_THREADS",
                                     std::to_string(choice::rasteriserThreads("egl") + 3));
        const choice::ChosenCostModel moreThreads = choice::chooseCostModel("egl", "llvmpipe A");
        EXPECT_NE(moreThreads.warning.find("rasteriser threads"), std::string::npos)
            << moreThreads.warning;
        EXPECT_EQ(moreThreads.model.ms, choice::costModelShipped("egl").ms);
    }
    // A backend the file has no model for: the shipped one, quietly.
    const choice::ChosenCostModel cpu =
        choice::chooseCostModel("cpu", choice::cpuDriverDescription());
    EXPECT_EQ(cpu.warning, "");
    EXPECT_EQ(cpu.source, "shipped");
}

// Every backend that draws triangles, Mesa's drivers included, has a shipped model and may be
// calibrated into the file (issue 41: each driver its own cost constants); exact has neither.
TEST(CostFile, EveryDriverHasItsOwnModel) {
    std::set<std::string> calibrated(std::begin(choice::kCalibratedBackends),
                                     std::end(choice::kCalibratedBackends));
    for (const std::string& name : render::backendNames()) {
        EXPECT_EQ(calibrated.count(name), name == "exact" ? 0u : 1u) << name;
        if (name != "exact") EXPECT_NO_THROW(choice::costModelShipped(name)) << name;
    }
    EXPECT_THROW(choice::costModelShipped("exact"), Error);
    // softpipe's is its own: its per-pixel Phong light term is not llvmpipe's.
    EXPECT_NE(choice::costModelShipped("egl:softpipe").ms, choice::costModelShipped("egl").ms);
    EXPECT_EQ(choice::costModelShipped("egl:llvmpipe").ms, choice::costModelShipped("egl").ms);
    test::TempDir dir;
    const auto path = dir / "cost-model.json";
    writeText(path, choice::costFileText({fitted("egl:softpipe", "softpipe"),
                                          fitted("egl:zink", "zink (llvmpipe)")}));
    const std::vector<choice::FittedModel> back = choice::readCostFile(path);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].backend, "egl:softpipe");
    EXPECT_EQ(back[1].backend, "egl:zink");
}

TEST(CostFile, ABrokenOrMissingFileIsNamedAndTheShippedModelDecides) {
    test::TempDir dir;
    const auto path = dir / "cost-model.json";
    const std::string good = choice::costFileText({fitted("egl", "llvmpipe A")});
    const auto refused = [&](const std::string& text, const std::string& expected) {
        writeText(path, text);
        try {
            choice::readCostFile(path);
            ADD_FAILURE() << "accepted: " << text.substr(0, 200);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
        }
    };
    const auto replaced = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    };
    refused("{", "");
    refused("[]", "not a cost model");
    refused(replaced("shadelab-cost-model", "other"), "not a cost model");
    refused(replaced("\"version\": 1", "\"version\": 2"), "version 2");
    refused(replaced("\"egl\"", "\"vulkan\""), "unknown backend");
    refused(replaced("\"frame\": ", "\"frame\": -1, \"x\": "), "");
    refused(replaced("\"phong.half_light\"", "\"phong.other\""), "phong.half_light");
    refused(std::string(100, '[') + std::string(100, ']'), "");
    {
        std::string two = choice::costFileText({fitted("egl", "A"), fitted("egl", "B")});
        refused(two, "a second model for egl");
    }
    // chooseCostModel: the broken file in a warning, the shipped model.
    writeText(path, "{");
    const ScopedVariable named("SHADELAB_COST_MODEL", path.string());
    const choice::ChosenCostModel broken = choice::chooseCostModel("egl", "llvmpipe A");
    EXPECT_NE(broken.warning.find(path.string()), std::string::npos) << broken.warning;
    EXPECT_EQ(broken.model.ms, choice::costModelShipped("egl").ms);
    // A file named but missing is a warning too; none named and none there is quiet.
    const ScopedVariable missing("SHADELAB_COST_MODEL", (dir / "none.json").string());
    EXPECT_NE(choice::chooseCostModel("egl", "A").warning.find("none.json"), std::string::npos);
    const ScopedVariable unnamed("SHADELAB_COST_MODEL", "");
    const ScopedVariable config("XDG_CONFIG_HOME", dir.path().string());
    EXPECT_EQ(choice::costFilePath(), dir / "shadelab" / "cost-model.json");
    EXPECT_EQ(choice::chooseCostModel("egl", "A").warning, "");
}

} // namespace
} // namespace shadelab
