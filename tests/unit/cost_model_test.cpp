// --mode auto's cost model (choice/cost_model.h): its constants are the fit of the committed
// bench cells they were fitted to (docs/trade/cost-model.json) by bench::fitCostModel, and the
// fit describes those cells.
#include <cmath>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/bench_table.h"
#include "bench/cost_fit.h"
#include "choice/cost_model.h"
#include "core/error.h"

namespace shadelab {
namespace {

bench::BenchResults committedBench() {
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/docs/trade/cost-model.json");
    EXPECT_TRUE(in) << "docs/trade/cost-model.json";
    return bench::resultsFromJson(nlohmann::json::parse(in));
}

void expectClose(double expected, double actual, const std::string& what) {
    EXPECT_NEAR(actual, expected, 1e-3 * std::abs(expected) + 1e-12) << what;
}

std::string asCode(const choice::CostModel& m) {
    const auto cost = [](const choice::DrawCost& c) { return fmt::format("{{{:.4g}, {:.4g}}}", c.msPerTriangle, c.msPerPixel); };
    return fmt::format("{{{:.4g}, {}, {}, {}}}", m.frameMs, cost(m.flat), cost(m.gouraud), cost(m.phong));
}

TEST(CostModel, ConstantsAreTheFitOfTheCommittedBench) {
    const bench::BenchResults results = committedBench();
    for (render::BackendKind backend : {render::BackendKind::Egl, render::BackendKind::Osmesa, render::BackendKind::Cpu}) {
        const std::string name = render::toString(backend);
        const bench::CostModelFit fit = bench::fitCostModel(results, backend);
        const choice::CostModel& model = choice::measuredCostModel(name);
        const std::string expected = fmt::format("static const CostModel {}{};", name, asCode(fit.model));
        RecordProperty("fit_" + name, expected);
        expectClose(fit.model.frameMs, model.frameMs, expected + " (frame)");
        for (ShadingMode mode : kAllShadingModes) {
            const bench::FitQuality& q = fit.of(mode);
            RecordProperty(fmt::format("fit_{}_{}_relative_error", name, toString(mode)),
                           fmt::format("median {:.3f}, largest {:.3f}, over {} cells", q.medianRelativeError,
                                       q.largestRelativeError, q.cells));
            const std::string what = fmt::format("{} (the fit, {})", expected, toString(mode));
            expectClose(fit.model.of(mode).msPerTriangle, model.of(mode).msPerTriangle, what + " per triangle");
            expectClose(fit.model.of(mode).msPerPixel, model.of(mode).msPerPixel, what + " per pixel");
            // The fit describes the cells it came from: half of them within a quarter.
            EXPECT_LT(q.medianRelativeError, 0.25) << what;
            EXPECT_GE(q.cells, 40u) << what;
        }
        // What auto relies on: a Phong pixel costs more than a Gouraud one (the fragment shader
        // lights it), and a triangle costs something.
        EXPECT_GT(model.phong.msPerPixel, 2.0 * model.gouraud.msPerPixel) << name;
        EXPECT_GT(model.gouraud.msPerTriangle, 0.0) << name;
    }
}

TEST(CostModel, RefusesABackendItHasNoModelOf) {
    EXPECT_THROW(choice::measuredCostModel("exact"), Error);
}

TEST(CostModel, FitRecoversAKnownModelAndNeedsEnoughCellsOfEveryMode) {
    // Rows made from a known model, so the fit must find it (one that ignored a column fails).
    const choice::CostModel truth{0.2, {1e-4, 5e-6}, {8e-5, 6e-6}, {7e-5, 2e-5}};
    bench::BenchResults results;
    for (ShadingMode mode : kAllShadingModes)
        for (int t : {48, 512, 4096, 32768})
            for (int p : {1000, 50000, 400000}) {
                bench::BenchRow row;
                row.cell.mode = mode;
                row.triangles = static_cast<std::size_t>(t);
                row.coveredPixels = static_cast<std::size_t>(p);
                row.timing.medianMs = truth.frameMs + truth.ms(mode, row.triangles, row.coveredPixels);
                results.rows.push_back(row);
            }
    const bench::CostModelFit fit = bench::fitCostModel(results, render::BackendKind::Egl);
    expectClose(truth.frameMs, fit.model.frameMs, "frame");
    for (ShadingMode mode : kAllShadingModes) {
        expectClose(truth.of(mode).msPerTriangle, fit.model.of(mode).msPerTriangle, toString(mode));
        expectClose(truth.of(mode).msPerPixel, fit.model.of(mode).msPerPixel, toString(mode));
        EXPECT_LT(fit.of(mode).largestRelativeError, 1e-9);
    }
    EXPECT_THROW(bench::fitCostModel(results, render::BackendKind::Osmesa), Error); // no osmesa rows
}

} // namespace
} // namespace shadelab
