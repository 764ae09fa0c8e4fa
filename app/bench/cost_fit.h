#pragma once
// The cost model of `--mode auto` (choice/cost_model.h) fitted to the bench's measured frames:
// per backend and mode, frame_ms_median = fixed + per triangle x triangles + per pixel x
// covered_pixels over the one-light, highp, perspective cells (the drawings auto chooses
// among), by least squares on the relative error (the cells span 0.3 to 300 ms, and each
// should count alike), every coefficient kept >= 0.
#include <string>

#include "bench/bench_run.h"
#include "choice/cost_model.h"

namespace shadelab::bench {

struct CostFit {
    choice::DrawCost cost;
    std::size_t cells = 0;
    double medianRelativeError = 0.0; // |fit - measured| / measured, over the cells
    double largestRelativeError = 0.0;
};

// Throws Error when the results have fewer than 3 such cells of that backend and mode.
CostFit fitDrawCost(const BenchResults& results, render::BackendKind backend, ShadingMode mode);

struct CostModelFit {
    choice::CostModel model;
    CostFit flat, gouraud, phong;
};
CostModelFit fitCostModel(const BenchResults& results, render::BackendKind backend);

} // namespace shadelab::bench
