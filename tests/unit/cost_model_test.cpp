// --mode auto's cost model (choice/cost_model.h): its constants are the fit of the committed
// bench (docs/trade/bench.json) by bench::fitCostModel, and the fit describes those cells.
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
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/docs/trade/bench.json");
    EXPECT_TRUE(in) << "docs/trade/bench.json";
    return bench::resultsFromJson(nlohmann::json::parse(in));
}

void expectClose(double expected, double actual, const std::string& what) {
    EXPECT_NEAR(actual, expected, 1e-3 * std::abs(expected) + 1e-12) << what;
}

std::string asCode(const choice::DrawCost& c) {
    return fmt::format("{{{:.4g}, {:.4g}, {:.4g}}}", c.fixedMs, c.msPerTriangle, c.msPerPixel);
}

TEST(CostModel, ConstantsAreTheFitOfTheCommittedBench) {
    const bench::BenchResults results = committedBench();
    for (render::BackendKind backend : {render::BackendKind::Egl, render::BackendKind::Osmesa, render::BackendKind::Cpu}) {
        const std::string name = render::toString(backend);
        const bench::CostModelFit fit = bench::fitCostModel(results, backend);
        const choice::CostModel& model = choice::measuredCostModel(name);
        const std::string expected = fmt::format("{}: flat {}, gouraud {}, phong {}", name, asCode(fit.model.flat),
                                                 asCode(fit.model.gouraud), asCode(fit.model.phong));
        RecordProperty("fit_" + name, expected);
        for (ShadingMode mode : kAllShadingModes) {
            const bench::CostFit& f = mode == ShadingMode::Flat      ? fit.flat
                                      : mode == ShadingMode::Gouraud ? fit.gouraud
                                                                     : fit.phong;
            RecordProperty(fmt::format("fit_{}_{}_median_relative_error", name, toString(mode)),
                           fmt::format("{:.3f} over {} cells, largest {:.3f}", f.medianRelativeError, f.cells,
                                       f.largestRelativeError));
            const std::string what = fmt::format("{} {} (the fit: {})", name, toString(mode), expected);
            expectClose(f.cost.fixedMs, model.of(mode).fixedMs, what + " fixed");
            expectClose(f.cost.msPerTriangle, model.of(mode).msPerTriangle, what + " per triangle");
            expectClose(f.cost.msPerPixel, model.of(mode).msPerPixel, what + " per pixel");
            // The fit describes the cells it came from: half of them within a quarter.
            EXPECT_LT(f.medianRelativeError, 0.25) << what;
            EXPECT_GE(f.cells, 40u) << what;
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

TEST(CostModel, FitRecoversAKnownModelAndNeedsEnoughCells) {
    // Rows made from a known cost, so the fit must find it (a fit that ignored a column fails).
    bench::BenchResults results;
    const choice::DrawCost truth{0.2, 1e-4, 5e-6};
    for (int t : {48, 512, 4096, 32768})
        for (int p : {1000, 50000, 400000}) {
            bench::BenchRow row;
            row.cell.mode = ShadingMode::Gouraud;
            row.triangles = static_cast<std::size_t>(t);
            row.coveredPixels = static_cast<std::size_t>(p);
            row.timing.medianMs = truth.ms(row.triangles, row.coveredPixels);
            results.rows.push_back(row);
        }
    const bench::CostFit fit = bench::fitDrawCost(results, render::BackendKind::Egl, ShadingMode::Gouraud);
    expectClose(truth.fixedMs, fit.cost.fixedMs, "fixed");
    expectClose(truth.msPerTriangle, fit.cost.msPerTriangle, "per triangle");
    expectClose(truth.msPerPixel, fit.cost.msPerPixel, "per pixel");
    EXPECT_LT(fit.largestRelativeError, 1e-9);
    EXPECT_THROW(bench::fitDrawCost(results, render::BackendKind::Egl, ShadingMode::Phong), Error);
}

} // namespace
} // namespace shadelab
