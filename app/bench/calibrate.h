#pragma once
// `shadelab calibrate` (docs/auto.md "The cost model"): the cost model's terms measured on this
// machine. Frames of scenes chosen to move the terms apart (the bench's sphere, torus, teapot,
// textured plane, facet and lit sphere at several tessellations and sizes; grids of compact
// triangles against strips of slivers of the same area and count; many small draws; what
// `--mode auto` draws for three of the bench's scenes), each timed in every mode on each
// backend, and the terms fitted to them (bench/cost_fit.h).
#include <functional>
#include <string>
#include <vector>

#include "bench/cost_fit.h"
#include "choice/cost_model.h"
#include "render/backend.h"

namespace shadelab::bench {

struct CalibrationOptions {
    std::vector<render::BackendKind> backends{render::BackendKind::Egl,
                                              render::BackendKind::Osmesa};
    double msPerCell = 80.0; // each cell's timed frames last at least this long, a round
    int minimumFrames = 3;
    int rounds = 3;     // over all the cells of a backend, one after another; a cell's time is
                        // the median of its rounds' medians
    bool small = false; // a few cells only (the tests'): the fit's terms are not all measured
    std::function<void(int done, int total, const std::string& label)> progress;
};

// One timed cell.
struct CalibrationCell {
    std::string label; // "sphere:32 phong 800x600", "strips 4096x1 gouraud 1920x1080"
    std::string study; // what it is there to move: "bench", "sliver", "compact", "draws", "auto"
    ShadingMode mode = ShadingMode::Phong;
    choice::CostTerms counts{};
    double measuredMs = 0.0; // the median of the rounds' median frames
    double fittedMs = 0.0;   // the fitted model's
};

struct BackendCalibration {
    render::BackendKind backend = render::BackendKind::Egl;
    std::string driver;  // the GL strings ("OpenGL ES 3.2 Mesa 22.3.6, llvmpipe ...")
    int threads = 0;     // llvmpipe's rasteriser threads (LP_NUM_THREADS, else the CPUs)
    std::string machine; // machineDescription()
    choice::CostModel model;
    std::vector<CalibrationCell> cells;
    FitQuality quality;   // of the fit over its own cells
    double seconds = 0.0; // what measuring took
};

std::vector<BackendCalibration> calibrate(const CalibrationOptions& options);

} // namespace shadelab::bench
