#include "choice/predict.h"

#include <array>

#include "choice/predict_refinement.h"
#include "choice/simplified_bound.h"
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

// Phong the only candidate, at `pixels`.
Prediction phongOnly(const Candidate& phong, std::size_t pixels) {
    Prediction p;
    p.pixels = pixels;
    p.candidates = {phong};
    return p;
}

// What each mode costs drawing the mesh as it is, from its window's sums.
struct WholeMs {
    double phong, flat, gouraud;
};

WholeMs wholeMs(const PrimitiveCost& msOf, const WindowSum& sum, std::size_t triangles,
                const ModelBox& box) {
    const auto msWhole = [&](ShadingMode mode) {
        return msOf.ms(mode, wholeWork(sum, mode, triangles, box));
    };
    WholeMs ms;
    ms.phong = msWhole(ShadingMode::Phong);
    ms.flat = msWhole(ShadingMode::Flat);
    ms.gouraud = msWhole(ShadingMode::Gouraud);
    return ms;
}

// Whether flat or Gouraud as they are beats Phong by the margin. Where neither does there is
// nothing to bound: a cut only adds to Gouraud's work (the pixels stay, the pieces' set-ups and
// edges add), so no candidate can. The counts are a pass over the window, far less than the
// bound's.
bool unrefinedCanBeatPhong(const WholeMs& ms) {
    return ms.flat <= (1.0 - kPhongMargin) * ms.phong ||
           ms.gouraud <= (1.0 - kPhongMargin) * ms.phong;
}

// Flat and Gouraud with the mesh as it is, each bounded by its triangles' largest bound.
void addBoundedCandidates(const std::vector<TriangleBound>& bounds, std::size_t triangles,
                          const WholeMs& ms, int budget, double within,
                          std::vector<Candidate>& candidates) {
    double flatBound = 0.0, gouraudBound = 0.0;
    for (const TriangleBound& b : bounds) {
        flatBound = std::max(flatBound, b.flat);
        gouraudBound = std::max(gouraudBound, b.own);
    }
    candidates.push_back(
        boundedCandidate({ShadingMode::Flat, {}}, triangles, flatBound, ms.flat, budget, within));
    candidates.push_back(boundedCandidate({ShadingMode::Gouraud, {}}, triangles, gouraudBound,
                                          ms.gouraud, budget, within));
}

// Refined Gouraud: each triangle cut so that its pieces' bound is within budget, if that
// can cost less than the cheapest drawing within budget so far.
void addRefinedCandidate(const RefinementInput& in, const PrimitiveCost& msOf, double phongMs,
                         int budget, std::vector<Candidate>& candidates) {
    const double bestMs = costToBeat(candidates, phongMs);
    if (budget > 0 && !candidates[1].withinBudget && candidates[1].costMs < bestMs) {
        if (std::optional<Candidate> refined = refinedGouraud(in, msOf, bestMs))
            candidates.push_back(std::move(*refined));
    }
}

// The simplified candidate (choice/simplified_bound.h), if any, before Phong, and the choice
// made again: it is weighed however the mesh's own triangles fared, since a mesh whose vertices
// cost more than Phong's fragments save is what it is for.
Prediction withSimplified(Prediction p, std::optional<Candidate> simplified) {
    if (simplified) p.candidates.insert(p.candidates.end() - 1, std::move(*simplified));
    p.chosen = chooseCandidate(p.candidates);
    return p;
}

// Whether the simplified candidate already costs no more than flat or Gouraud with the mesh as
// it is: then neither can win (a cut only adds to Gouraud's work), and nothing is bounded.
bool simplifiedBeatsUnrefined(const std::optional<Candidate>& simplified, const WholeMs& ms) {
    return simplified && simplified->costMs <= std::min(ms.flat, ms.gouraud);
}

} // namespace

Prediction predictDrawing(const Scene& scene, std::size_t instanceIndex, const Frame& phongFrame,
                          int budget, const CostModel& cost, const PredictOptions& options) {
    const Instance& instance = scene.instances.at(instanceIndex);
    const Mesh& given = scene.meshes.at(instance.mesh);
    const std::size_t triangles = given.triangleCount();
    const bool doubleSided = scene.materialOf(given).doubleSided;
    const PrimitiveCost msOf{scene, given, phongFrame, cost};
    Candidate phong = phongCandidate(triangles);
    // Where flat and Gouraud, with the mesh's own triangles, cost more than Phong at every
    // pixel count the primitive can cover (its bounding box on screen), Phong is the choice
    // and there is nothing to bound: a fine mesh, whose vertices cost more than Phong's
    // fragments save (sphere:1024 at 800x600: Gouraud 87 ms, Phong 70 ms in docs/trade/bench.json).
    // Within budget: bound < E (then rounding keeps every pixel within E), less 1/64 step for
    // the GPU's float arithmetic. A triangle's bound is tightened (sampled) only where the
    // analytic one is not already within.
    const double within = budget - 1.0 / 64.0;
    const ModelBox box = modelBox(given);
    const std::size_t most = boxPixels(box, instance, phongFrame);
    const auto simplified = [&] {
        return simplifiedCandidate(scene, instanceIndex, phongFrame, within, msOf, options);
    };
    if (phongCheapestUpTo(scene, given, phongFrame, box, most, cost)) {
        phong.costMs = msOf.ms(ShadingMode::Phong, meshWork(given, instance, phongFrame,
                                                            doubleSided, ShadingMode::Phong));
        return withSimplified(phongOnly(phong, most), simplified());
    }
    // The screen area is at most the image's.
    const WindowTriangles window = windowTriangles(given, instance, phongFrame, doubleSided);
    const WindowSum sum = windowSum(window, triangles, phongFrame);
    const std::size_t pixels = static_cast<std::size_t>(
        std::min(sum.area, static_cast<double>(phongFrame.width) * phongFrame.height));
    const WholeMs ms = wholeMs(msOf, sum, triangles, box);
    phong.costMs = ms.phong;
    std::optional<Candidate> fewer = simplified();
    if (!unrefinedCanBeatPhong(ms) || simplifiedBeatsUnrefined(fewer, ms))
        return withSimplified(phongOnly(phong, pixels), std::move(fewer));
    const Mesh mesh = given.normalsAsInterpolated ? given : withNormals(given, phongFrame.normals);
    const std::vector<TriangleBound> bounds =
        boundTriangles(scene, mesh, instance, phongFrame, options, within);
    Prediction p;
    p.pixels = pixels;
    addBoundedCandidates(bounds, triangles, ms, budget, within, p.candidates);
    // Before the refinement, which need not beat them (what it must beat: costToBeat).
    if (fewer) p.candidates.push_back(std::move(*fewer));
    const RefinementInput in{scene,  mesh,   instance, phongFrame, options,
                             window, bounds, within,   doubleSided};
    addRefinedCandidate(in, msOf, phong.costMs, budget, p.candidates);
    p.candidates.push_back(phong);
    p.chosen = chooseCandidate(p.candidates); // never dearer than Phong by the model
    return p;
}

} // namespace shadelab::choice
