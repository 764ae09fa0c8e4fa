#pragma once
// `--mode auto`'s measured choice, the oracle (docs/auto.md): for every primitive of the scene
// (a mesh under its instance), the cheapest drawing whose pixels stay within E steps of the
// lecture's Phong shading of the same mesh on the same backend. The candidates are flat,
// Gouraud on the mesh as it is, Gouraud on the mesh subdivided where it misses (refine.h), and
// Phong; each is drawn and measured, "cheapest" is the cost model's (cost_model.h), and the
// chosen drawings are drawn together and measured once more before they are returned.
#include <cstddef>
#include <string>
#include <vector>

#include "choice/cost_model.h"
#include "choice/predict.h"
#include "choice/refine.h"

namespace shadelab::choice {

// Pixels covered in only one of the chosen image and the Phong image may be at most this
// fraction of the image (a subdivided edge may snap a pixel differently): 0.01%.
inline constexpr double kCoverageTolerance = 1e-4;

struct PrimitiveDecision {
    std::size_t instance = 0;
    std::string mesh; // the mesh's name ("" when the file has none)
    std::size_t trianglesBefore = 0;
    std::size_t pixels = 0;            // covered in the Phong image
    std::vector<Candidate> candidates; // what was drawn and measured, in the order tried
    std::size_t chosen = 0;            // index into candidates
    int largest = 0; // the chosen drawing's, measured with every choice in place (-1: predicted,
                     // not measured)
    std::size_t coveredInOneOnly = 0;

    const Candidate& choice() const { return candidates[chosen]; }
};

struct AutoDecision {
    int budget = 0;
    std::vector<PrimitiveDecision> primitives; // one per instance, in the scene's order
    std::size_t imagePixels = 0;
    // Pixels the chosen image covers that the Phong image does not, or the reverse, over all
    // primitives (a primitive counts only those the Phong image gave it).
    std::size_t coveredInOneOnly = 0;
    // Images drawn to decide, the Phong reference included (0: predicted, or E = 0).
    int imagesDrawn = 0;
    bool predicted = false; // by the a priori bound (predictDrawings), not by drawing
    double decideMs = 0.0;  // wall time taken to decide, measured by the caller (0: not measured)
    // The cost model's whole frame, the chosen drawings and every primitive in Phong (< 0: not
    // priced), and where the model came from ("shipped", "calibrated: FILE (DATE)"): set by the
    // caller.
    double frameMs = -1.0, phongFrameMs = -1.0;
    std::string costModel;

    std::vector<DrawingChoice> choices() const;
    std::string mix() const; // "2 phong, 5 gouraud x4, 1 gouraud + phong": the choices by how many
                             // primitives took each
    double costMs() const;   // the chosen drawings' cost
    double phongCostMs() const; // every primitive in Phong
};

// `phongFrame`: the frame in Phong (its instanceModes empty). `budget` in 8-bit steps, 0 to
// 255; 0 chooses Phong everywhere without drawing. Throws Error for a frame auto cannot
// choose for (screen-space interpolation, where no candidate converges to Phong).
AutoDecision chooseDrawings(const Scene& scene, const Frame& phongFrame, int budget,
                            const CostModel& cost, const DrawScene& draw);

// What the draws of `drawing` for the scene's instance `instance` cost in `frame` by the model.
double drawingMs(const Scene& scene, std::size_t instance, const Frame& frame,
                 const DrawingChoice& drawing, const CostModel& cost);

// The predicted choice: per primitive, the cheapest drawing whose a priori bound is within
// budget (predict.h), without drawing anything. Same refusals as chooseDrawings.
AutoDecision predictDrawings(const Scene& scene, const Frame& phongFrame, int budget,
                             const CostModel& cost, const PredictOptions& options = {});

} // namespace shadelab::choice
