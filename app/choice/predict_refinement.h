#pragma once
// The refined Gouraud candidate of `--mode auto`'s prediction (choice/predict.h): from the mesh
// as it is, each triangle over budget is cut finer (or drawn in Phong, a mixed drawing) until
// every piece's bound is within budget, as long as that can cost less than the cheapest drawing
// within budget so far. Each round cuts the mesh (scene/subdivision.h) and bounds the pieces
// (choice/triangle_bound.h); what the cut costs is counted from its pieces as drawn.
#include <optional>
#include <vector>

#include "choice/candidate.h"
#include "choice/cost_model.h"
#include "choice/draw_work.h"
#include "choice/triangle_bound.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

// What a draw of these counts costs in a mode, with the primitive's shaders (lights, texture).
struct PrimitiveCost {
    const Scene& scene;
    const Mesh& mesh; // the primitive as given
    const Frame& frame;
    const CostModel& cost;

    double ms(ShadingMode mode, const DrawWork& work) const;
};

// The fewer-triangles candidate (choice/simplified_bound.h, choice/patch_bound.h): `simplified`
// drawn in Phong as `instance`, within budget by its bound, priced by `cost`; not measured yet.
Candidate fewerTriangles(Mesh simplified, const Instance& instance, const PrimitiveCost& cost);

struct RefinementInput {
    const Scene& scene;
    const Mesh& mesh; // with the normals Gouraud and Phong use (withNormals)
    const Instance& instance;
    const Frame& frame;
    const PredictOptions& options;
    const WindowTriangles& window;            // the mesh as given, in the window
    const std::vector<TriangleBound>& bounds; // per triangle of the mesh as it is
    double within;                            // a bound below it is within budget
    bool doubleSided;
};

// The cut drawing whose pieces are all within budget, if one is found that costs less than
// `bestMs` (what a cut must beat: candidate.h) within 16 rounds and the subdivision's limit.
std::optional<Candidate> refinedGouraud(const RefinementInput& in, const PrimitiveCost& cost,
                                        double bestMs);

} // namespace shadelab::choice
