// The bench matrix (app/bench/bench_matrix.h): the lights study's cells and the lights they
// are drawn with.
#include <algorithm>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "bench/bench_figures.h"
#include "bench/bench_matrix.h"
#include "core/error.h"

namespace shadelab::bench {
namespace {

TEST(BenchMatrix, TheLightsStudyCrossesEveryLightCount) {
    BenchConfig config = quickConfig();
    config.scenes = {benchScene("lights")};
    config.budgets.clear(); // the modes only
    std::set<int> counts;
    for (const BenchCell& cell : expandMatrix(config))
        counts.insert(cell.lights);
    EXPECT_EQ(counts, (std::set<int>{1, 2, 4, 8}));
    EXPECT_EQ(expandMatrix(config).size(), 3u * 4u * config.modes.size() * config.backends.size() *
                                               config.precisions.size() * config.sizes.size());
    // Every other scene has one light.
    for (const BenchCell& cell : expandMatrix(quickConfig()))
        if (cell.scene.name != "lights") {
            EXPECT_EQ(cell.lights, 1) << cell.label();
        }
    EXPECT_THROW(benchScene("candles"), Error);
}

// N lights: the first is the one light of a single-light cell; all lie as far from the
// sphere's centre, at the same depth, turned about the view axis in equal steps; diffuse is
// shared out (the sum is the one light's), specular is each light's whole.
TEST(BenchMatrix, SeveralLightsAreTheOneLightTurnedAboutTheViewAxis) {
    const BenchConfig config = quickConfig();
    const BenchScene scene = benchScene("lights");
    const Scene framing = framingScene(scene);
    BenchCell cell{scene,
                   ShadingMode::Phong,
                   16,
                   render::BackendKind::Egl,
                   Precision::Highp,
                   Interpolation::Perspective,
                   config.sizes.front(),
                   1};
    const Frame single = cellFrame(framing, cell, config);
    ASSERT_EQ(single.lights.size(), 1u);
    const LightEye one = single.lights.front();
    const dvec3 centerEye = dvec3(single.eyeFromWorld * dvec4(boundingSphere(framing).center, 1.0));
    const dvec3 offset = dvec3(one.position) - centerEye;

    for (int n : {2, 4, 8}) {
        cell.lights = n;
        const Frame frame = cellFrame(framing, cell, config);
        ASSERT_EQ(frame.lights.size(), static_cast<std::size_t>(n));
        vec3 diffuseSum(0.0f);
        for (int i = 0; i < n; ++i) {
            const LightEye& light = frame.lights[static_cast<std::size_t>(i)];
            const dvec3 o = dvec3(light.position) - centerEye;
            EXPECT_EQ(light.position.w, 1.0f);
            EXPECT_NEAR(glm::length(o), glm::length(offset), 1e-4 * glm::length(offset))
                << n << " " << i;
            EXPECT_NEAR(o.z, offset.z, 1e-4 * glm::length(offset)) << n << " " << i;
            const double angle =
                std::atan2(offset.x * o.y - offset.y * o.x, offset.x * o.x + offset.y * o.y);
            const double expected =
                std::remainder(2.0 * glm::pi<double>() * i / n, 2.0 * glm::pi<double>());
            EXPECT_NEAR(angle, expected, 1e-5) << n << " " << i;
            EXPECT_EQ(light.specular, one.specular);
            diffuseSum += light.diffuse;
        }
        EXPECT_NEAR(glm::length(diffuseSum - one.diffuse), 0.0f, 1e-6f) << n;
        EXPECT_NEAR(glm::length(dvec3(frame.lights[0].position) - dvec3(one.position)), 0.0,
                    1e-4 * glm::length(offset));
    }
}

// Auto cells (issue 20): per scene, tessellation and size, one per budget on each GPU backend
// (cpu only where no GPU backend is measured), at highp, perspective, the scene's first light
// count, right after their group's mode cells; none where highp is not measured.
TEST(BenchMatrix, AutoCellsPerBudgetOnTheGpuBackendsAtHighp) {
    BenchConfig config = fullConfig();
    EXPECT_EQ(config.budgets, (std::vector<int>{1, 2, 4, 8}));
    std::size_t autos = 0, expected = 0;
    for (const BenchScene& scene : config.scenes)
        expected +=
            scene.tessellations.size() * sizesOf(scene, config).size() * 2 /* egl, osmesa */ * 4;
    const std::vector<BenchCell> cells = expandMatrix(config);
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const BenchCell& cell = cells[i];
        if (!cell.isAuto()) continue;
        ++autos;
        EXPECT_TRUE(render::isGpu(cell.backend)) << cell.label();
        EXPECT_EQ(cell.precision, Precision::Highp) << cell.label();
        EXPECT_EQ(cell.interpolation, Interpolation::Perspective) << cell.label();
        EXPECT_EQ(cell.lights, cell.scene.lightCounts.front()) << cell.label();
        EXPECT_EQ(cell.mode, ShadingMode::Phong) << cell.label(); // what it is measured against
        EXPECT_EQ(cell.modeName(), "auto");
        // After the mode cells of its group.
        for (std::size_t j = i + 1; j < cells.size(); ++j) {
            if (cells[j].scene.name == cell.scene.name &&
                cells[j].tessellation == cell.tessellation) {
                EXPECT_TRUE(cells[j].isAuto()) << cells[j].label();
            }
        }
    }
    EXPECT_EQ(autos, expected);
    // The torus and the teapot are measured at 1920x1080 too (where Phong is expensive).
    for (const char* name : {"torus", "teapot", "sphere"}) {
        bool large = false;
        for (const BenchCell& cell : cells)
            large = large || (cell.scene.name == name && cell.size.width == 1920);
        EXPECT_TRUE(large) << name;
    }
    const BenchCell& first =
        *std::find_if(cells.begin(), cells.end(), [](const BenchCell& c) { return c.isAuto(); });
    EXPECT_EQ(first.label(), "sphere:8 auto 1 egl highp 400x300");

    BenchConfig cpuOnly = quickConfig();
    cpuOnly.backends = {render::BackendKind::Cpu};
    std::size_t cpuAutos = 0;
    for (const BenchCell& cell : expandMatrix(cpuOnly))
        cpuAutos += cell.isAuto() && cell.backend == render::BackendKind::Cpu;
    EXPECT_GT(cpuAutos, 0u);
    BenchConfig mediumOnly = quickConfig();
    mediumOnly.precisions = {Precision::Mediump};
    for (const BenchCell& cell : expandMatrix(mediumOnly))
        EXPECT_FALSE(cell.isAuto()) << cell.label();
}

} // namespace
} // namespace shadelab::bench

namespace shadelab::bench {
namespace {

// A Pareto chart per GPU backend (issue 41: one per Mesa driver): the shown backend's is
// pareto.png, each other GPU backend's is named after it; the cpu backend gets none.
TEST(BenchFigures, EachOtherGpuBackendHasAParetoChartOfItsOwn) {
    BenchConfig config;
    config.backends = {render::BackendKind::EglLlvmpipe, render::BackendKind::Cpu,
                       render::BackendKind::EglSoftpipe, render::BackendKind::EglZink};
    EXPECT_EQ(shownBackend(config), render::BackendKind::EglLlvmpipe);
    const std::vector<render::BackendKind> others = otherGpuBackends(config);
    ASSERT_EQ(others.size(), 2u);
    EXPECT_EQ(paretoChartName(others[0]), "pareto-egl-softpipe");
    EXPECT_EQ(paretoChartName(others[1]), "pareto-egl-zink");
    config.backends = {render::BackendKind::Egl, render::BackendKind::Cpu};
    EXPECT_TRUE(otherGpuBackends(config).empty());
}

} // namespace
} // namespace shadelab::bench
