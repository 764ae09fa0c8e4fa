#pragma once
// `--mode auto`'s prediction (issue 20, docs/auto.md "The a priori bound"): for every triangle
// of a primitive, an upper bound of how far flat and Gouraud shading can be from the lecture's
// Phong shading of the same mesh, from what is known before drawing (the triangle in eye space,
// how fast N, L, V and R turn across it, the shininess, the lights, the colours). It sets each
// triangle's subdivision level and each primitive's drawing without rendering anything.
//
// The bound itself is choice/triangle_bound.h; the window pass, choice/window_coverage.h; the
// refined Gouraud candidate, choice/predict_refinement.h.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "choice/candidate.h"
#include "choice/cost_model.h"
#include "choice/draw_work.h"
#include "choice/triangle_bound.h"
#include "choice/window_coverage.h"
#include "scene/scene.h"
#include "shading/drawing_choice.h"
#include "shading/frame.h"

namespace shadelab::choice {

// Whether Phong costs no more than flat and Gouraud with the mesh as it is, with up to
// `pixels` blocks and halves shaded (the costs are linear in the counts: both ends are checked;
// what the triangles cost is the same in every mode). Then Phong is the prediction's choice without
// bounding anything: predictDrawing checks it for the primitive's boxPixels, and so can a viewer
// whose camera moved, without predicting.
bool phongCheapestUpTo(const Scene& scene, const Mesh& mesh, const Frame& frame,
                       const ModelBox& box, std::size_t pixels, const CostModel& cost);

// The prediction for a primitive: each drawing's bound (Candidate::bound; `largest` is -1, as
// nothing is drawn), within budget when bound < E (then rounding keeps every pixel within E),
// its cost, and the cheapest.
struct Prediction {
    std::vector<Candidate> candidates; // flat, gouraud, gouraud refined (if any), phong
    std::size_t pixels = 0;
    std::size_t chosen = 0;
};
Prediction predictDrawing(const Scene& scene, std::size_t instance, const Frame& phongFrame,
                          int budget, const CostModel& cost, const PredictOptions& options = {});

} // namespace shadelab::choice
