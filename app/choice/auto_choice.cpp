#include "choice/auto_choice.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "choice/simplified_bound.h"
#include "core/error.h"

namespace shadelab::choice {
namespace {

std::size_t coverageAllowance(const Frame& frame) {
    return static_cast<std::size_t>(kCoverageTolerance * static_cast<double>(frame.width) *
                                    frame.height);
}

Candidate measured(const Scene& scene, std::size_t instance, const Frame& frame,
                   DrawingChoice drawing, const Measurement& m, int budget, std::size_t allowance,
                   const CostModel& cost) {
    Candidate c;
    c.drawing = std::move(drawing);
    c.triangles = m.triangles;
    c.largest = m.largest;
    c.coveredInOneOnly = m.coveredInOneOnly;
    c.costMs = drawingMs(scene, instance, frame, c.drawing, cost);
    c.withinBudget = m.largest <= budget && m.coveredInOneOnly <= allowance;
    return c;
}

// Phong for a primitive; priced (a pass over its window) unless E = 0 asks nothing of the cost.
Candidate phongCandidate(const Scene& scene, std::size_t instance, const Frame& frame,
                         const CostModel& cost, bool priced = true) {
    Candidate c;
    c.drawing = {ShadingMode::Phong, {}};
    c.triangles = scene.meshes.at(scene.instances.at(instance).mesh).triangleCount();
    if (priced) c.costMs = drawingMs(scene, instance, frame, c.drawing, cost);
    c.withinBudget = true; // the reference itself
    return c;
}

std::size_t cheapestWithinBudget(const std::vector<Candidate>& candidates) {
    std::size_t best = candidates.size();
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (candidates[i].withinBudget &&
            (best == candidates.size() || candidates[i].costMs < candidates[best].costMs))
            best = i;
    return best;
}

// About the most triangles at which Gouraud still costs less than `limitMs` for these pixels:
// a mesh cut evenly into small pieces, each with half a vertex, set up half the time (the front
// faces), and a block of its own at its edges besides the pixels' blocks.
std::size_t trianglesBelow(const Scene& scene, std::size_t instance, const Frame& frame,
                           const CostModel& cost, double limitMs, std::size_t pixels) {
    const Mesh& mesh = scene.meshes.at(scene.instances.at(instance).mesh);
    DrawShape shape = drawShape(scene, mesh, frame, ShadingMode::Gouraud);
    shape.work.blocks = static_cast<double>(pixels) / 16.0;
    const double fixed = cost.drawMs(shape);
    shape.work = {};
    shape.work.triangles = 1.0;
    shape.work.vertices = 0.5;
    shape.work.rasterised = 0.5;
    shape.work.blocks = 0.5;
    const double perTriangle = cost.drawMs(shape);
    const double spare = limitMs - fixed;
    if (spare <= 0.0) return 1;
    if (perTriangle <= 0.0) return 0; // no limit
    return static_cast<std::size_t>(std::ceil(spare / perTriangle));
}

} // namespace

std::size_t chooseCandidate(const std::vector<Candidate>& candidates) {
    std::size_t phong = candidates.size();
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (candidates[i].drawing.plainPhong()) phong = i;
    const std::size_t best = cheapestWithinBudget(candidates);
    if (phong == candidates.size() || best == candidates.size() || best == phong) return best;
    return candidates[best].costMs <= (1.0 - kPhongMargin) * candidates[phong].costMs ? best
                                                                                      : phong;
}

double drawingMs(const Scene& scene, std::size_t instance, const Frame& frame,
                 const DrawingChoice& drawing, const CostModel& cost) {
    double sum = 0.0;
    for (const DrawShape& draw : choiceDraws(scene, instance, frame, drawing))
        sum += cost.drawMs(draw);
    return sum;
}

std::string Candidate::name() const {
    if (drawing.simplifies() && blocks.patches)
        return fmt::format("{} simplified", toString(drawing.mode));
    if (drawing.simplifies())
        return fmt::format("{} coarse x{}", toString(drawing.mode), blocks.largest);
    if (drawing.mode != ShadingMode::Gouraud) return toString(drawing.mode);
    int finest = 1;
    for (std::size_t t = 0; t < drawing.levels.size(); ++t)
        if (drawing.phong.empty() || !drawing.phong[t])
            finest = std::max(finest, drawing.levels[t]);
    const std::string gouraud =
        finest <= 1 ? std::string("gouraud") : fmt::format("gouraud x{}", finest);
    return drawing.mixed() ? fmt::format("{} + phong {}", gouraud, drawing.phongCount()) : gouraud;
}

std::vector<DrawingChoice> AutoDecision::choices() const {
    std::vector<DrawingChoice> out;
    for (const PrimitiveDecision& p : primitives)
        out.push_back(p.choice().drawing);
    return out;
}

std::string AutoDecision::mix() const {
    std::vector<std::pair<std::string, int>> counts;
    for (const PrimitiveDecision& p : primitives) {
        std::string name = p.choice().name();
        // A mixed drawing by its kind, not its count of Phong triangles ("gouraud x4 + phong").
        if (const auto plus = name.find(" + phong"); plus != std::string::npos)
            name = name.substr(0, plus + 8);
        auto it = std::find_if(counts.begin(), counts.end(),
                               [&](const auto& c) { return c.first == name; });
        if (it == counts.end())
            counts.emplace_back(name, 1);
        else
            ++it->second;
    }
    std::string text;
    for (const auto& [name, count] : counts)
        text += fmt::format("{}{} {}", text.empty() ? "" : ", ", count, name);
    return text;
}

double AutoDecision::costMs() const {
    double sum = 0.0;
    for (const PrimitiveDecision& p : primitives)
        sum += p.choice().costMs;
    return sum;
}

double AutoDecision::phongCostMs() const {
    double sum = 0.0;
    for (const PrimitiveDecision& p : primitives)
        for (const Candidate& c : p.candidates)
            if (c.drawing.plainPhong()) sum += c.costMs;
    return sum;
}

namespace {
// What both ways of choosing start from: the refusals, the frame in Phong, a decision per
// primitive naming it.
AutoDecision startDecision(const Scene& scene, const Frame& phongFrame, int budget, Frame& frame) {
    if (budget < 0 || budget > 255)
        throw Error("--max-error {}: must be between 0 and 255 steps", budget);
    if (phongFrame.interpolation == Interpolation::Screen)
        throw Error(
            "--mode auto: --interpolation screen distorts every candidate differently and none "
            "converges to Phong; use perspective");
    frame = phongFrame;
    frame.mode = ShadingMode::Phong;
    frame.instanceModes.clear();
    AutoDecision decision;
    decision.budget = budget;
    decision.imagePixels =
        static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
    decision.primitives.resize(scene.instances.size());
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        PrimitiveDecision& p = decision.primitives[i];
        const Mesh& mesh = scene.meshes.at(scene.instances[i].mesh);
        p.instance = i;
        p.mesh = mesh.name;
        p.trianglesBefore = mesh.triangleCount();
    }
    return decision;
}
} // namespace

AutoDecision predictDrawings(const Scene& scene, const Frame& phongFrame, int budget,
                             const CostModel& cost, const PredictOptions& options) {
    Frame frame;
    AutoDecision decision = startDecision(scene, phongFrame, budget, frame);
    decision.predicted = true;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        PrimitiveDecision& p = decision.primitives[i];
        p.largest = -1;
        if (budget == 0) {
            p.candidates = {phongCandidate(scene, i, frame, cost, false)};
        } else {
            Prediction prediction = predictDrawing(scene, i, frame, budget, cost, options);
            p.pixels = prediction.pixels;
            p.candidates = std::move(prediction.candidates);
            p.chosen = prediction.chosen;
        }
    }
    return decision;
}

namespace {
// Flat and Gouraud as they are: every primitive in one image each.
void addUnrefinedCandidates(const Scene& scene, const Frame& frame, int budget,
                            std::size_t allowance, const CostModel& cost,
                            const PhongReference& reference, const DrawScene& draw,
                            AutoDecision& decision) {
    const std::size_t n = scene.instances.size();
    for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud}) {
        const std::vector<DrawingChoice> all(n, DrawingChoice{mode, {}});
        const std::vector<Measurement> m = measureAll(scene, frame, all, reference, draw);
        ++decision.imagesDrawn;
        for (std::size_t i = 0; i < n; ++i) {
            PrimitiveDecision& p = decision.primitives[i];
            p.candidates.push_back(
                measured(scene, i, frame, {mode, {}}, m[i], budget, allowance, cost));
        }
    }
}

// The prediction's simplified drawings (choice/simplified_bound.h), measured: every primitive
// that has one drawn so in one image. Measured, not bounded: each is within budget where its
// pixels are.
void addSimplifiedCandidates(const Scene& scene, const Frame& frame, int budget,
                             std::size_t allowance, const CostModel& cost,
                             const PhongReference& reference, const DrawScene& draw,
                             AutoDecision& decision) {
    const std::size_t n = scene.instances.size();
    std::vector<std::optional<Candidate>> simplified(n);
    std::vector<DrawingChoice> all(n, DrawingChoice{ShadingMode::Phong, {}});
    for (std::size_t i = 0; i < n; ++i) {
        const PrimitiveCost msOf{scene, scene.meshes.at(scene.instances[i].mesh), frame, cost};
        simplified[i] = simplifiedCandidate(scene, i, frame, budget - 1.0 / 64.0, msOf, {});
        if (simplified[i]) all[i] = simplified[i]->drawing;
    }
    if (std::none_of(simplified.begin(), simplified.end(),
                     [](const std::optional<Candidate>& c) { return c.has_value(); }))
        return;
    const std::vector<Measurement> m = measureAll(scene, frame, all, reference, draw);
    ++decision.imagesDrawn;
    for (std::size_t i = 0; i < n; ++i) {
        if (!simplified[i]) continue;
        Candidate c = measured(scene, i, frame, all[i], m[i], budget, allowance, cost);
        c.blocks = simplified[i]->blocks;
        decision.primitives[i].candidates.push_back(std::move(c));
    }
}

// Phong last among each primitive's candidates; then refined Gouraud where neither is within
// budget, and only while it can be cheaper than the cheapest drawing within budget so far
// (Phong at worst).
std::vector<RefineRequest> addPhongAskRefinement(const Scene& scene, const Frame& frame,
                                                 const CostModel& cost, AutoDecision& decision) {
    std::vector<RefineRequest> requests;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        PrimitiveDecision& p = decision.primitives[i];
        p.candidates.push_back(phongCandidate(scene, i, frame, cost));
        const std::size_t best = chooseCandidate(p.candidates);
        if (!p.candidates[best].drawing.plainPhong() || p.pixels == 0) continue;
        const Candidate& gouraud = p.candidates[1];
        if (gouraud.withinBudget) continue;
        // A cut pays only where it beats Phong by the margin.
        const std::size_t stop = trianglesBelow(
            scene, i, frame, cost, (1.0 - kPhongMargin) * p.candidates[best].costMs, p.pixels);
        if (stop != 0 && stop <= p.trianglesBefore) continue; // cannot pay off at any level
        requests.push_back({i, stop});
    }
    return requests;
}

// The refined drawings, before Phong among the candidates of the primitives that asked.
void addRefinedCandidates(const Scene& scene, const Frame& frame,
                          const std::vector<RefineRequest>& requests, int budget,
                          std::size_t allowance, const CostModel& cost,
                          const PhongReference& reference, const DrawScene& draw,
                          AutoDecision& decision) {
    const std::vector<Refinement> refined =
        refineGouraudAll(scene, frame, requests, budget, reference, draw);
    int rounds = 0;
    for (std::size_t r = 0; r < requests.size(); ++r) {
        rounds = std::max(rounds, refined[r].rounds);
        PrimitiveDecision& p = decision.primitives[requests[r].instance];
        Candidate c = measured(scene, requests[r].instance, frame, refined[r].choice,
                               refined[r].measurement, budget, allowance, cost);
        if (!refined[r].withinBudget) c.withinBudget = false;
        if (c.drawing.subdivides()) p.candidates.insert(p.candidates.end() - 1, std::move(c));
    }
    decision.imagesDrawn += rounds;
}

// The chosen drawings together, measured once more: a primitive whose pixels another's
// choice changed (where they meet) and that misses the budget falls back to Phong. Returns
// whether a choice changed.
bool remeasureTogether(const Scene& scene, const Frame& frame, int budget, std::size_t allowance,
                       const PhongReference& reference, const DrawScene& draw,
                       AutoDecision& decision) {
    std::size_t extra = 0;
    const std::vector<Measurement> m =
        measureAll(scene, frame, decision.choices(), reference, draw, &extra);
    ++decision.imagesDrawn;
    bool changed = false;
    decision.coveredInOneOnly = extra;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        PrimitiveDecision& p = decision.primitives[i];
        p.largest = m[i].largest;
        p.coveredInOneOnly = m[i].coveredInOneOnly;
        decision.coveredInOneOnly += m[i].coveredInOneOnly;
        if (!p.choice().drawing.plainPhong() &&
            (m[i].largest > budget || m[i].coveredInOneOnly > allowance)) {
            p.candidates[p.chosen].withinBudget = false;
            p.chosen = chooseCandidate(p.candidates);
            changed = true;
        }
    }
    return changed;
}
} // namespace

AutoDecision chooseDrawings(const Scene& scene, const Frame& phongFrame, int budget,
                            const CostModel& cost, const DrawScene& draw) {
    Frame frame;
    AutoDecision decision = startDecision(scene, phongFrame, budget, frame);
    const std::size_t n = scene.instances.size();
    if (budget == 0) { // Phong itself: nothing to measure
        for (std::size_t i = 0; i < n; ++i)
            decision.primitives[i].candidates = {phongCandidate(scene, i, frame, cost, false)};
        return decision;
    }

    const PhongReference reference = phongReference(scene, frame, draw);
    decision.imagesDrawn = 1;
    const std::size_t allowance = coverageAllowance(frame);
    for (std::size_t i = 0; i < n; ++i)
        decision.primitives[i].pixels = reference.pixelsOf[i];

    addUnrefinedCandidates(scene, frame, budget, allowance, cost, reference, draw, decision);
    addSimplifiedCandidates(scene, frame, budget, allowance, cost, reference, draw, decision);
    const std::vector<RefineRequest> requests = addPhongAskRefinement(scene, frame, cost, decision);
    if (!requests.empty())
        addRefinedCandidates(scene, frame, requests, budget, allowance, cost, reference, draw,
                             decision);
    for (PrimitiveDecision& p : decision.primitives)
        p.chosen = chooseCandidate(p.candidates);
    while (remeasureTogether(scene, frame, budget, allowance, reference, draw, decision)) {
    }
    return decision;
}

} // namespace shadelab::choice
