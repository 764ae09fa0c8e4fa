#include "bench/bench_figures.h"

#include <algorithm>

#include <fmt/format.h>

#include "bench/contact_sheet.h"
#include "compare/image_compare.h"
#include "core/image_io.h"
#include "plot/chart.h"

namespace shadelab::bench {
// The page, charts and colours of plot/.
using namespace plot;
namespace {

// A chart's definition: drawn as PNG, SVG or both.
struct Chart {
    ChartAxes axes;
    std::vector<ChartSeries> series;
};

// What every figure shows, for its title: "egl highp, 800x600".
std::string shownSettings(const BenchConfig& config) {
    return fmt::format("{} {}, {}", render::toString(shownBackend(config)),
                       toString(shownPrecision(config)), sizeText(referenceSize(config)));
}

// A point at a row's median time and its error, the time's interquartile range as its bar.
ChartPoint timeAgainstError(const BenchRow& row) {
    ChartPoint point{row.timing.medianMs, row.accuracy.rmse, std::to_string(row.cell.tessellation)};
    point.xLow = row.timing.q1Ms;
    point.xHigh = row.timing.q3Ms;
    return point;
}

constexpr const char* kTimeAxis =
    "median frame time, ms (draw + glFinish); bars: first to third quartile";

// The axes of a chart of frame time (log) against error (log).
ChartAxes timeAgainstErrorAxes(std::string title) {
    ChartAxes axes;
    axes.title = std::move(title);
    axes.xLabel = kTimeAxis;
    axes.yLabel = "RMSE against the exact image, 8-bit steps";
    axes.logX = true;
    axes.logY = true;
    return axes;
}

// The Pareto chart of `backend` (the shown one, or another GPU backend: a chart per driver), at
// the shown precision and size.
Chart paretoChart(const BenchResults& results, const BenchScene& scene,
                  render::BackendKind backend) {
    const BenchConfig& config = results.config;
    const auto drawnHere = [&](const BenchCell& cell) {
        return cell.backend == backend && cell.precision == shownPrecision(config) &&
               isAtReferenceSize(config, cell);
    };
    std::vector<ChartSeries> series;
    for (std::size_t m = 0; m < config.modes.size(); ++m) {
        ChartSeries curve;
        curve.name = toString(config.modes[m]);
        curve.color = chartColor(m);
        for (const BenchRow& row : results.rows)
            if (!row.cell.isAuto() && row.cell.scene.name == scene.name &&
                row.cell.mode == config.modes[m] && drawnHere(row.cell) &&
                row.cell.interpolation == Interpolation::Perspective &&
                row.cell.lights == shownLightCount(scene))
                curve.points.push_back(timeAgainstError(row));
        series.push_back(std::move(curve));
    }
    // --mode auto at each budget: its predicted choice per tessellation.
    for (std::size_t b = 0; b < config.budgets.size(); ++b) {
        ChartSeries curve;
        curve.name = fmt::format("auto {}", config.budgets[b]);
        curve.color = chartColor(config.modes.size() + b);
        curve.dashes = kVariantDashes;
        for (const BenchRow& row : results.rows)
            if (row.cell.isAuto() && row.cell.budget == config.budgets[b] &&
                row.cell.scene.name == scene.name && drawnHere(row.cell))
                curve.points.push_back(timeAgainstError(row));
        if (!curve.points.empty()) series.push_back(std::move(curve));
    }
    return {timeAgainstErrorAxes(
                fmt::format("{}: frame time against error ({} {}, {}), labelled by tessellation",
                            scene.name, render::toString(backend), toString(shownPrecision(config)),
                            sizeText(referenceSize(config)))),
            std::move(series)};
}

// Phong on every backend and precision measured, beside the Pareto chart's one (egl highp):
// the first scene at the reference size, a curve per backend and precision, labelled by
// tessellation. Phong: the mode whose per-fragment pow() mediump changes most.
Chart backendsChart(const BenchResults& results, const BenchScene& scene) {
    const BenchConfig& config = results.config;
    std::vector<ChartSeries> series;
    for (render::BackendKind backend : config.backends)
        for (Precision precision : config.precisions) {
            ChartSeries curve;
            curve.name = fmt::format("{} {}", render::toString(backend), toString(precision));
            curve.color = chartColor(series.size());
            if (precision == Precision::Mediump) curve.dashes = kVariantDashes;
            for (const BenchRow& row : results.rows)
                if (!row.cell.isAuto() && row.cell.scene.name == scene.name &&
                    row.cell.mode == ShadingMode::Phong && row.cell.backend == backend &&
                    row.cell.precision == precision && isAtReferenceSize(config, row.cell) &&
                    row.cell.interpolation == Interpolation::Perspective &&
                    row.cell.lights == shownLightCount(scene))
                    curve.points.push_back(timeAgainstError(row));
            if (!curve.points.empty()) series.push_back(std::move(curve));
        }
    return {timeAgainstErrorAxes(fmt::format(
                "{}: Phong on every backend and precision ({}), labelled by tessellation",
                scene.name, sizeText(referenceSize(config)))),
            std::move(series)};
}

Chart perspectiveChart(const BenchResults& results, const BenchScene& scene) {
    const BenchConfig& config = results.config;
    std::vector<ChartSeries> series;
    std::size_t colour = 0;
    for (ShadingMode mode : config.modes)
        for (Interpolation interpolation : {Interpolation::Perspective, Interpolation::Screen}) {
            ChartSeries curve;
            curve.name = fmt::format("{} {}", toString(mode), toString(interpolation));
            curve.color = chartColor(colour++);
            if (interpolation == Interpolation::Screen) curve.dashes = kVariantDashes;
            for (const BenchRow& row : results.rows)
                if (!row.cell.isAuto() && row.cell.scene.name == scene.name &&
                    row.cell.mode == mode && row.cell.interpolation == interpolation &&
                    isShown(config, row.cell) && row.cell.lights == shownLightCount(scene))
                    curve.points.push_back(
                        {static_cast<double>(row.cell.tessellation), row.accuracy.rmse, ""});
            series.push_back(std::move(curve));
        }
    ChartAxes axes;
    axes.title = fmt::format("textured plane at a grazing angle: error by subdivision ({})",
                             shownSettings(config));
    axes.xLabel = "quads per side";
    axes.yLabel = "RMSE against the exact image, 8-bit steps";
    axes.logX = true;
    axes.logY = true;
    axes.xTicksAtData = true;
    return {axes, std::move(series)};
}

// The lights study: median frame time against the light count, one curve per mode at the
// coarsest and at the finest tessellation (per-vertex against per-fragment lighting).
Chart lightsChart(const BenchResults& results, const BenchScene& scene) {
    const BenchConfig& config = results.config;
    std::vector<ChartSeries> series;
    std::vector<int> shownTessellations{scene.tessellations.front()};
    if (scene.tessellations.size() > 1) shownTessellations.push_back(scene.tessellations.back());
    std::size_t colour = 0;
    for (ShadingMode mode : config.modes)
        for (int t : shownTessellations) {
            ChartSeries curve;
            curve.name = fmt::format("{}, {} segments", toString(mode), t);
            curve.color = chartColor(colour++);
            if (t != shownTessellations.front()) curve.dashes = kVariantDashes;
            for (const BenchRow& row : results.rows)
                if (!row.cell.isAuto() && row.cell.scene.name == scene.name &&
                    row.cell.mode == mode && row.cell.tessellation == t &&
                    isShown(config, row.cell)) {
                    ChartPoint point{static_cast<double>(row.cell.lights), row.timing.medianMs, ""};
                    point.yLow = row.timing.q1Ms;
                    point.yHigh = row.timing.q3Ms;
                    curve.points.push_back(point);
                }
            std::sort(curve.points.begin(), curve.points.end(),
                      [](const ChartPoint& a, const ChartPoint& b) { return a.x < b.x; });
            series.push_back(std::move(curve));
        }
    ChartAxes axes;
    axes.title = fmt::format("sphere: frame time by light count ({})", shownSettings(config));
    axes.xLabel = "point lights (one shader variant each)";
    axes.yLabel = "median frame time, ms (draw + glFinish); bars: first to third quartile";
    axes.logX = false;
    axes.logY = true;
    axes.xTicksAtData = true;
    return {axes, std::move(series)};
}

// The first scene's shown cells: a row per mode, a column per tessellation, each the render
// and its difference heatmap against the exact image.
Image contactSheet(const BenchResults& results) {
    const BenchConfig& config = results.config;
    const BenchScene& scene = config.scenes.front();
    ContactSheet sheet;
    sheet.title = fmt::format("{}: renders and their errors against the exact image ({})",
                              scene.name, shownSettings(config));
    for (ShadingMode mode : config.modes)
        sheet.rowHeaders.push_back(toString(mode));
    for (int t : scene.tessellations)
        sheet.columnHeaders.push_back(std::to_string(t));
    sheet.imageLabels = {"render", "error"};
    sheet.keyTitle = "error heatmap:";
    sheet.key = heatmapKey();
    // What the renders are cleared to (bench_matrix.cpp: 0.1 grey, alpha 0, as unorm8).
    const Rgba8 background{26, 26, 26, 0};
    sheet.cells.assign(config.modes.size(), std::vector<ContactCell>(scene.tessellations.size()));
    for (const auto& [index, image] : results.images) {
        const BenchRow& row = results.rows[index];
        const auto mode = std::find(config.modes.begin(), config.modes.end(), row.cell.mode);
        const auto column = std::find(scene.tessellations.begin(), scene.tessellations.end(),
                                      row.cell.tessellation);
        if (row.cell.scene.name != scene.name || mode == config.modes.end() ||
            column == scene.tessellations.end())
            continue;
        const ExactImage* exact = results.exactFor(row.cell);
        ContactCell& cell =
            sheet.cells[static_cast<std::size_t>(mode - config.modes.begin())]
                       [static_cast<std::size_t>(column - scene.tessellations.begin())];
        cell.images = {image,
                       exact ? differenceHeatmap(image, exact->result.color, background) : Image()};
        cell.caption =
            fmt::format("RMSE {:.2f}, highlight {:.2f}\n{:.2f} ms, {} triangles", row.accuracy.rmse,
                        row.accuracy.highlightRmse, row.timing.medianMs, row.triangles);
    }
    return drawContactSheet(sheet);
}

} // namespace

std::vector<render::BackendKind> otherGpuBackends(const BenchConfig& config) {
    std::vector<render::BackendKind> others;
    for (render::BackendKind backend : config.backends)
        if (render::isGpu(backend) && backend != shownBackend(config) &&
            std::find(others.begin(), others.end(), backend) == others.end())
            others.push_back(backend);
    return others;
}

std::string paretoChartName(render::BackendKind backend) {
    std::string name = std::string("pareto-") + render::toString(backend);
    std::replace(name.begin(), name.end(), ':', '-');
    return name;
}

Figures drawFigures(const BenchResults& results, ChartFormats formats) {
    Figures figures;
    const BenchConfig& config = results.config;
    if (config.scenes.empty()) return figures;
    std::vector<std::pair<std::string, Chart>> charts;
    charts.emplace_back("pareto",
                        paretoChart(results, config.scenes.front(), shownBackend(config)));
    // Each other GPU backend (another Mesa driver) its own.
    for (render::BackendKind backend : otherGpuBackends(config))
        charts.emplace_back(paretoChartName(backend),
                            paretoChart(results, config.scenes.front(), backend));
    // Beside it, where more than egl highp was measured.
    if (config.backends.size() * config.precisions.size() > 1)
        charts.emplace_back("backends", backendsChart(results, config.scenes.front()));
    for (const BenchScene& scene : config.scenes)
        if (scene.interpolationStudy)
            charts.emplace_back("perspective", perspectiveChart(results, scene));
    for (const BenchScene& scene : config.scenes)
        if (scene.name == "lights" && scene.lightCounts.size() > 1)
            charts.emplace_back("lights", lightsChart(results, scene));
    for (const auto& [name, chart] : charts) {
        if (formats.png) {
            const std::vector<std::uint8_t> png =
                encodePng(drawChart(chart.axes, chart.series), name + ".png");
            figures.files.emplace_back(name + ".png", std::string(png.begin(), png.end()));
        }
        if (formats.svg)
            figures.files.emplace_back(name + ".svg", drawChartSvg(chart.axes, chart.series));
    }
    // A picture of renders, so PNG in either format; only with the renders it shows (a run's,
    // not `bench --from`'s).
    if (!results.images.empty()) {
        const std::vector<std::uint8_t> png = encodePng(contactSheet(results), "contact-sheet.png");
        figures.files.emplace_back("contact-sheet.png", std::string(png.begin(), png.end()));
    }
    return figures;
}

} // namespace shadelab::bench
