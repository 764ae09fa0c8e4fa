#pragma once
// The bench's pictures, drawn from its results: the Pareto chart (frame time against error,
// one curve per mode and auto budget, labelled by tessellation; one more per other GPU backend,
// e.g. another Mesa driver: pareto-egl-softpipe), the backends chart (Phong on
// every backend and precision), the perspective-distortion chart (the textured plane's error by
// subdivision, both interpolations), the lights chart (time by light count), each as PNG and
// SVG, and the contact sheet (renders and their error heatmaps, mode by tessellation), a PNG.
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_run.h"
#include "core/image.h"

namespace shadelab::bench {

// Which files each chart becomes (`bench --chart-format`); the contact sheet is a PNG in
// either, as it shows renders.
struct ChartFormats {
    bool png = true, svg = true;
};

struct Figures {
    std::vector<std::pair<std::string, std::string>> files; // file name ("pareto.svg") -> its bytes
};

Figures drawFigures(const BenchResults& results, ChartFormats formats = {});

// The GPU backends measured besides the one the figures show (shownBackend), in their order,
// each with a Pareto chart of its own named paretoChartName ("pareto-egl-softpipe").
std::vector<render::BackendKind> otherGpuBackends(const BenchConfig& config);
std::string paretoChartName(render::BackendKind backend);

} // namespace shadelab::bench
