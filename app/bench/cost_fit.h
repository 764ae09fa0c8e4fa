#pragma once
// The cost model of `--mode auto` (choice/cost_model.h) fitted to the bench's measured frames:
// per backend, frame_ms_median = frame + per triangle[mode] x triangles + per pixel[mode] x
// covered_pixels over the one-light, highp, perspective cells of the three modes together (the
// drawings auto chooses among; the frame's part is shared, as clearing and finishing a frame do
// not depend on the mode), by least squares on the relative error (the cells span 0.3 to 300
// ms, and each should count alike), every coefficient kept >= 0. The cells must be one
// shard's (one machine's): merged shards are refused.
#include "bench/bench_run.h"
#include "choice/cost_model.h"

namespace shadelab::bench {

struct FitQuality {
    std::size_t cells = 0;
    double medianRelativeError = 0.0; // |fit - measured| / measured, over the mode's cells
    double largestRelativeError = 0.0;
};

struct CostModelFit {
    choice::CostModel model;
    FitQuality flat, gouraud, phong;
    const FitQuality& of(ShadingMode mode) const {
        return mode == ShadingMode::Flat ? flat : mode == ShadingMode::Gouraud ? gouraud : phong;
    }
};

// Throws Error when the results have fewer than 3 such cells of a mode on that backend.
CostModelFit fitCostModel(const BenchResults& results, render::BackendKind backend);

} // namespace shadelab::bench
