#include "choice/predict.h"

#include <array>

#include "choice/predict_refinement.h"
#include "scene/normals.h"

namespace shadelab::choice {

bool phongCheapestUpTo(const Scene& scene, const Mesh& mesh, const Frame& frame,
                       const ModelBox& box, std::size_t pixels, const CostModel& cost) {
    // The modes differ only in their own terms (draw, vertices, blocks and halves shaded), each
    // linear in the counts: Phong is cheapest at every count the primitive can reach (none to
    // `pixels` blocks and halves: each shaded has a pixel inside) when it is at both ends.
    const double triangles = static_cast<double>(mesh.triangleCount());
    const auto ms = [&](ShadingMode mode, double shaded) {
        DrawShape shape = drawShape(scene, mesh, frame, mode);
        shape.work.draws = 1.0;
        shape.work.vertices = mode == ShadingMode::Flat ? 3.0 * triangles : box.vertexRuns;
        shape.work.blocks = shaded;
        shape.work.halves = shaded;
        return cost.drawMs(shape);
    };
    for (const double shaded : {0.0, static_cast<double>(pixels)}) {
        const double phong = ms(ShadingMode::Phong, shaded);
        if (ms(ShadingMode::Flat, shaded) < phong || ms(ShadingMode::Gouraud, shaded) < phong)
            return false;
    }
    return true;
}

namespace {

// Phong, with the mesh as it is: bound 0, always within budget (its cost is set by the caller).
Candidate phongCandidate(std::size_t triangles) {
    Candidate phong;
    phong.drawing = {ShadingMode::Phong, {}};
    phong.triangles = triangles;
    phong.largest = -1;
    phong.bound = 0.0;
    phong.withinBudget = true;
    return phong;
}

// The mesh's work as it is, summed over its triangles (the positions are the given mesh's),
// and the front faces' screen area (both faces when double-sided).
struct WindowSum {
    DrawWork work;
    double area = 0.0;
};

WindowSum windowSum(const WindowTriangles& window, std::size_t triangles, const Frame& frame) {
    WindowSum sum;
    sum.work.triangles = static_cast<double>(triangles);
    for (std::size_t t = 0; t < triangles; ++t)
        if (window.drawn[t]) {
            sum.work += window.work(t, frame.width, frame.height);
            const std::array<dvec2, 3> c = window.corners(t);
            sum.area += 0.5 * std::abs((c[1].x - c[0].x) * (c[2].y - c[0].y) -
                                       (c[2].x - c[0].x) * (c[1].y - c[0].y));
        }
    return sum;
}

// One draw of the whole mesh in `mode`: its triangles' work, and the vertex shader's runs
// (three per triangle for flat, drawn unindexed).
DrawWork wholeWork(const WindowSum& sum, ShadingMode mode, std::size_t triangles,
                   const ModelBox& box) {
    DrawWork w = sum.work;
    w.draws = 1.0;
    w.vertices = mode == ShadingMode::Flat ? 3.0 * static_cast<double>(triangles) : box.vertexRuns;
    return w;
}

// Flat or Gouraud with the mesh as it is over budget or not: what it costs, its bound, and
// whether that is within budget.
Candidate boundedCandidate(DrawingChoice drawing, std::size_t triangles, double bound,
                           double costMs, int budget, double within) {
    Candidate c;
    c.drawing = std::move(drawing);
    c.triangles = triangles;
    c.largest = -1;
    c.bound = bound;
    c.costMs = costMs;
    c.withinBudget = budget > 0 && bound < within;
    return c;
}

// What a cut must beat: the cheapest candidate within budget so far, and Phong by the margin
// (candidate.h).
double costToBeat(const std::vector<Candidate>& candidates, double phongMs) {
    double bestMs = (1.0 - kPhongMargin) * phongMs;
    for (const Candidate& c : candidates)
        if (c.withinBudget) bestMs = std::min(bestMs, c.costMs);
    return bestMs;
}

} // namespace

Prediction predictDrawing(const Scene& scene, std::size_t instanceIndex, const Frame& phongFrame,
                          int budget, const CostModel& cost, const PredictOptions& options) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& given = scene.meshes.at(instance.mesh);
    const std::size_t triangles = given.triangleCount();
    const bool doubleSided = scene.materialOf(given).doubleSided;
    const PrimitiveCost msOf{scene, given, phongFrame, cost};
    Prediction p;
    Candidate phong = phongCandidate(triangles);
    // Where flat and Gouraud, with the mesh's own triangles, cost more than Phong at every
    // pixel count the primitive can cover (its bounding box on screen), Phong is the choice
    // and there is nothing to bound: a fine mesh, whose vertices cost more than Phong's
    // fragments save (sphere:1024 at 800x600: Gouraud 87 ms, Phong 70 ms in docs/trade/bench.json).
    const ModelBox box = modelBox(given);
    const std::size_t most = boxPixels(box, instance, phongFrame);
    if (phongCheapestUpTo(scene, given, phongFrame, box, most, cost)) {
        p.pixels = most;
        phong.costMs = msOf.ms(ShadingMode::Phong, meshWork(given, instance, phongFrame,
                                                            doubleSided, ShadingMode::Phong));
        p.candidates = {phong};
        return p;
    }
    // The screen area is at most the image's.
    const WindowTriangles window = windowTriangles(given, instance, phongFrame, doubleSided);
    const WindowSum sum = windowSum(window, triangles, phongFrame);
    const auto msWhole = [&](ShadingMode mode) {
        return msOf.ms(mode, wholeWork(sum, mode, triangles, box));
    };
    p.pixels = static_cast<std::size_t>(
        std::min(sum.area, static_cast<double>(phongFrame.width) * phongFrame.height));
    phong.costMs = msWhole(ShadingMode::Phong);
    // Nothing to bound where flat and Gouraud as they are do not beat Phong by the margin: a
    // cut only adds to Gouraud's work (the pixels stay, the pieces' set-ups and edges add), so
    // no candidate can. The counts are a pass over the window, far less than the bound's.
    if (!(msWhole(ShadingMode::Flat) <= (1.0 - kPhongMargin) * phong.costMs) &&
        !(msWhole(ShadingMode::Gouraud) <= (1.0 - kPhongMargin) * phong.costMs)) {
        p.candidates = {phong};
        return p;
    }
    // Within budget: bound < E (then rounding keeps every pixel within E), less 1/64 step for
    // the GPU's float arithmetic. A triangle's bound is tightened (sampled) only where the
    // analytic one is not already within.
    const double within = budget - 1.0 / 64.0;
    const Mesh mesh = given.normalsAsInterpolated ? given : withNormals(given, phongFrame.normals);
    const std::vector<TriangleBound> bounds =
        boundTriangles(scene, mesh, instance, phongFrame, options, within);
    double flatBound = 0.0, gouraudBound = 0.0;
    for (const TriangleBound& b : bounds) {
        flatBound = std::max(flatBound, b.flat);
        gouraudBound = std::max(gouraudBound, b.own);
    }
    p.candidates.push_back(boundedCandidate({ShadingMode::Flat, {}}, triangles, flatBound,
                                            msWhole(ShadingMode::Flat), budget, within));
    p.candidates.push_back(boundedCandidate({ShadingMode::Gouraud, {}}, triangles, gouraudBound,
                                            msWhole(ShadingMode::Gouraud), budget, within));

    // Refined Gouraud: each triangle cut so that its pieces' bound is within budget, if that
    // can cost less than the cheapest drawing within budget so far.
    const double bestMs = costToBeat(p.candidates, phong.costMs);
    if (budget > 0 && !p.candidates[1].withinBudget && p.candidates[1].costMs < bestMs) {
        const RefinementInput in{scene,  mesh,   instance, phongFrame, options,
                                 window, bounds, within,   doubleSided};
        if (std::optional<Candidate> refined = refinedGouraud(in, msOf, bestMs))
            p.candidates.push_back(std::move(*refined));
    }
    p.candidates.push_back(phong);
    p.chosen = chooseCandidate(p.candidates); // never dearer than Phong by the model
    return p;
}

} // namespace shadelab::choice
