#pragma once
// One drawing of a primitive that `--mode auto` weighed: measured by the oracle
// (auto_choice.h) or bounded by the prediction (predict.h). name() is in auto_choice.cpp.
#include <cstddef>
#include <string>

#include "shading/drawing_choice.h"

namespace shadelab::choice {

struct Candidate {
    DrawingChoice drawing;
    std::size_t triangles = 0;
    int largest = 0;                  // measured against Phong (Phong itself: 0, not drawn; -1: not measured)
    std::size_t coveredInOneOnly = 0; // of the primitive's pixels
    double costMs = 0.0;              // the cost model's, for its triangles and the pixels
    bool withinBudget = false;
    double bound = -1.0;              // predicted: the a priori bound, steps (< 0: not predicted)

    std::string name() const; // "flat", "gouraud", "gouraud x8" (the finest level), "phong"
};

} // namespace shadelab::choice
