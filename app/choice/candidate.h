#pragma once
// One drawing of a primitive that `--mode auto` weighed: measured by the oracle
// (auto_choice.h) or bounded by the prediction (predict.h). name() is in auto_choice.cpp.
#include <array>
#include <cstddef>
#include <iterator>
#include <string>
#include <vector>

#include "shading/drawing_choice.h"

namespace shadelab::choice {

// The sizes of a simplified drawing's blocks, cells a side (choice/simplified_bound.h).
inline constexpr int kSimplifiedBlockSizes[] = {2, 4, 8, 16};

// A simplified drawing's blocks: how many of each size are drawn coarse, and why the other cells
// keep their own triangles. For a mesh from a file (`patches`), the counts are of patches
// (scene/mesh_patches.h), `coarse` is per level (kPatchLevelErrors), `largest` is the coarsest
// level drawn (1 to 3).
struct SimplifiedBlocks {
    bool patches = false;
    int largest = 0; // cells a side of its largest block (0: not one)
    std::array<std::size_t, std::size(kSimplifiedBlockSizes)> coarse{}; // per size
    std::size_t cells = 0, cellsCoarse = 0; // in the mesh's charts, and in its coarse blocks
    std::size_t atContours = 0; // cells kept: a contour in or next to their block (the outline)
    std::size_t nearSheets = 0; // another sheet of the mesh nearer than the rays' runs
    std::size_t overBudget = 0; // the bound at E or above, or a cell left out
};

struct Candidate {
    DrawingChoice drawing;
    std::size_t triangles = 0;
    int largest = 0; // measured against Phong (Phong itself: 0, not drawn; -1: not measured)
    std::size_t coveredInOneOnly = 0; // of the primitive's pixels
    double costMs = 0.0;              // the cost model's, for its triangles and the pixels
    bool withinBudget = false;
    double bound = -1.0;       // predicted: the a priori bound, steps (< 0: not predicted)
    SimplifiedBlocks blocks{}; // a simplified drawing's blocks (largest 0: not one)

    std::string name() const; // "flat", "gouraud", "gouraud x8" (the finest level), "phong",
                              // "phong coarse x16" (the largest block), "phong
                              // simplified" (a file's mesh)
};

// A drawing other than Phong is chosen only where the model prices it at least this share
// below Phong: the model misses a frame by a median 2 to 8% (docs/auto.md "The cost model"),
// and a drawing predicted a few percent cheaper was measured a few percent dearer (the bench's
// sphere:8 and teapot:2 at 1920x1080), so a smaller predicted gain is not a gain.
inline constexpr double kPhongMargin = 0.1;

// The candidate to draw: the cheapest within budget by the model, and Phong (which is within
// every budget) unless that one is kPhongMargin cheaper than it; so never a drawing the model
// prices above Phong. `candidates` holds one Phong candidate; returns its index where nothing
// else qualifies.
std::size_t chooseCandidate(const std::vector<Candidate>& candidates);

} // namespace shadelab::choice
