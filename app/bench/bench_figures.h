#pragma once
// The bench's pictures, drawn from its results: the Pareto chart (frame time against error,
// one curve per mode, labelled by tessellation), the perspective-distortion chart (the
// textured plane's error by subdivision, both interpolations) and the contact sheet (renders
// and their error heatmaps, mode by tessellation).
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_run.h"
#include "core/image.h"

namespace shadelab::bench {

struct Figures {
    std::vector<std::pair<std::string, Image>> images; // file name -> picture
};

Figures drawFigures(const BenchResults& results);

} // namespace shadelab::bench
