#include "cli/auto_drawing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "choice/cost_file.h"
#include "choice/draw_work.h"
#include "cli/option_lists.h"
#include "core/error.h"
#include "core/text.h"
#include "render/draw_scene.h"
#include "scene/mesh_patches.h"

namespace shadelab::cli {
namespace {

std::string primitiveName(const choice::PrimitiveDecision& p) {
    return p.mesh.empty() ? fmt::format("{}", p.instance)
                          : fmt::format("{} {}", p.instance, p.mesh);
}

} // namespace

void addAutoOptions(CLI::App& command, AutoOptions& o) {
    command.add_option(
        "--max-error", o.maxError,
        fmt::format("with --mode auto: the error budget E, in 8-bit steps from Phong on the "
                    "same backend (0: Phong itself; default {})",
                    kDefaultMaxError));
    command.add_flag(
        "--explain", o.explain,
        "with --mode auto: print the decision per primitive (what was tried, what was chosen)");
    command.add_flag(
        "--verify", o.verify,
        "with --mode auto: measure the chosen drawings against Phong on the same backend, per "
        "primitive, and the predicted choice against the measured one; exit 1 over budget");
    command.add_flag(
        "--oracle", o.oracle,
        "with --mode auto: choose by drawing and measuring the candidates (slower) instead of by "
        "the a priori bound");
}

void checkAutoOptions(const AutoOptions& o, bool autoMode, const RenderOptions& render,
                      const std::vector<BackendKind>& drawnBy) {
    if (!autoMode) {
        if (o.maxError)
            throw Error("--max-error {}: only --mode auto takes an error budget", *o.maxError);
        if (o.explain) throw Error("--explain: only --mode auto has a decision to explain");
        if (o.verify) throw Error("--verify: only --mode auto has a choice to verify");
        if (o.oracle) throw Error("--oracle: only --mode auto makes a choice");
        return;
    }
    if (o.maxError && (*o.maxError < 0 || *o.maxError > 255))
        throw Error("--max-error {}: must be between 0 and 255 (8-bit steps)", *o.maxError);
    for (BackendKind backend : drawnBy)
        if (backend == BackendKind::Exact)
            throw Error(
                "--mode auto: the exact backend ray-casts the surfaces and draws no candidates; "
                "choose on egl (or egl:DRIVER), osmesa or cpu");
    // The budget is measured against Phong at highp (the cpu backend: float or double), and a
    // mediump drawing is not one of the candidates.
    if (render.precision == "mediump")
        throw Error(
            "--mode auto: the budget is measured against Phong at highp, and --precision mediump "
            "is not a candidate; leave --precision at highp");
    if (render.referencePrecision && *render.referencePrecision == "half")
        throw Error(
            "--mode auto: the budget is measured against Phong at highp, and --reference-precision "
            "half is mediump's emulation; use double or float");
    const std::vector<std::string> terms = splitList(render.lightTerms);
    if (render.renormalize || std::set<std::string>(terms.begin(), terms.end()).size() != 3)
        throw Error(
            "--mode auto: the budget is measured against the lecture's Phong, every term and the "
            "normal as interpolated; leave out --renormalize and --light-terms");
    if (render.interpolation == "screen")
        throw Error(
            "--mode auto: with --interpolation screen no candidate converges to Phong (each "
            "is distorted differently); use --interpolation perspective");
}

const choice::ChosenCostModel& costModelOf(BackendKind backend, render::GpuContexts& contexts) {
    const std::string driver = render::isGpu(backend) ? contexts.get(backend).description()
                                                      : choice::cpuDriverDescription();
    return choice::costModelFor(render::toString(backend), driver);
}

AutoDrawing makeAutoDrawing(const Scene& scene, const Frame& phongFrame, const AutoOptions& o,
                            BackendKind backend, const BackendOptions& backendOptions,
                            render::GpuContexts& contexts) {
    AutoDrawing drawing;
    const int budget = o.maxError.value_or(kDefaultMaxError);
    const choice::ChosenCostModel& chosen = costModelOf(backend, contexts);
    const choice::CostModel& cost = chosen.model;
    const auto start = std::chrono::steady_clock::now();
    drawing.decision =
        o.oracle ? choice::chooseDrawings(scene, phongFrame, budget, cost,
                                          render::drawSceneOn(backend, backendOptions, contexts))
                 : choice::predictDrawings(scene, phongFrame, budget, cost);
    drawing.decision.decideMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    drawing.frame = phongFrame;
    drawing.scene = withChoices(scene, drawing.frame, drawing.decision.choices());
    drawing.decision.costModel = chosen.source;
    if (budget > 0) { // E = 0 prices nothing: Phong itself
        // The frame's own part (clearing, writing back) and the draws the decision priced.
        const double frame = cost.frameMs({static_cast<double>(drawing.decision.imagePixels), {}});
        drawing.decision.frameMs = frame + drawing.decision.costMs();
        drawing.decision.phongFrameMs = frame + drawing.decision.phongCostMs();
    }
    return drawing;
}

bool Verification::withinBudget() const {
    for (const choice::Measurement& m : primitives)
        if (m.largest > budget) return false;
    return true;
}

std::vector<std::size_t> Verification::aboveBound(const choice::AutoDecision& decision) const {
    std::vector<std::size_t> out;
    if (!decision.predicted) return out;
    for (std::size_t i = 0; i < primitives.size() && i < decision.primitives.size(); ++i)
        // A bound b keeps the unrounded difference below b (and the GPU's float arithmetic within
        // 1/64 more), so the rounded values differ by less than b + 1 + 1/64.
        if (primitives[i].largest >= decision.primitives[i].choice().bound + 1.0 + 1.0 / 64.0)
            out.push_back(i);
    return out;
}

Verification verifyDrawings(const Scene& scene, const Frame& phongFrame,
                            const choice::AutoDecision& decision, BackendKind backend,
                            const BackendOptions& backendOptions, render::GpuContexts& contexts) {
    const choice::DrawScene draw = render::drawSceneOn(backend, backendOptions, contexts);
    const choice::PhongReference reference = choice::phongReference(scene, phongFrame, draw);
    Verification v;
    v.budget = decision.budget;
    v.primitives = choice::measureAll(scene, phongFrame, decision.choices(), reference, draw);
    if (decision.predicted && decision.budget > 0) {
        const auto start = std::chrono::steady_clock::now();
        v.oracle = choice::chooseDrawings(scene, phongFrame, decision.budget,
                                          costModelOf(backend, contexts).model, draw);
        v.oracle->decideMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
    }
    return v;
}

namespace {

std::string boundText(double bound) {
    if (bound < 0.0) return "-";
    return std::isinf(bound) ? std::string("unbounded") : fmt::format("{:.2f}", bound);
}

nlohmann::json boundJson(double bound) {
    return bound < 0.0 || std::isinf(bound) ? nlohmann::json() : nlohmann::json(bound);
}

// A simplified drawing in words: a procedural mesh's blocks, or a file's patches.
std::string blocksText(const choice::SimplifiedBlocks& b) {
    std::string sizes; // the largest first
    if (b.patches) {
        for (std::size_t i = kPatchLevelCount; i-- > 0;)
            if (b.coarse[i] > 0)
                sizes += fmt::format("{}{} at error {:g}", sizes.empty() ? "" : ", ", b.coarse[i],
                                     kPatchLevelErrors[i]);
        return fmt::format("{} of {} patches simplified (meshoptimizer, each patch's border "
                           "locked: {} of its extent); kept as they are: {} at a contour, {} "
                           "near another sheet, {} over budget",
                           b.cellsCoarse, b.cells, sizes, b.atContours, b.nearSheets, b.overBudget);
    }
    for (std::size_t i = b.coarse.size(); i-- > 0;)
        if (b.coarse[i] > 0)
            sizes +=
                fmt::format("{}{} of {}x{}", sizes.empty() ? "" : ", ", b.coarse[i],
                            choice::kSimplifiedBlockSizes[i], choice::kSimplifiedBlockSizes[i]);
    return fmt::format("{} of {} cells drawn in coarse blocks (the same surface, fewer "
                       "triangles: {} cells, each block two triangles); kept as they are: {} at a "
                       "contour, {} near another sheet, {} over budget",
                       b.cellsCoarse, b.cells, sizes, b.atContours, b.nearSheets, b.overBudget);
}

std::string percentOf(std::size_t part, std::size_t whole) {
    return fmt::format(
        "{:.4f}%", whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0);
}

} // namespace

void printExplanation(const choice::AutoDecision& d, BackendKind backend, std::ostream& out) {
    const std::string head =
        fmt::format("auto, within {} steps of phong on {}: {} ({} primitives)", d.budget,
                    render::toString(backend), d.mix(), d.primitives.size());
    if (d.budget == 0) {
        out << head << "; E = 0 is phong itself, nothing to decide\n";
        return;
    }
    const bool predicted = d.predicted;
    if (predicted)
        out << fmt::format("{}; cost {:.3f} ms, phong {:.3f} ms; predicted in {:.2f} ms, nothing "
                           "drawn to decide\n",
                           head, d.costMs(), d.phongCostMs(), d.decideMs);
    else
        out << fmt::format(
            "{}; cost {:.3f} ms, phong {:.3f} ms; {} images drawn to decide in {:.1f} ms\n", head,
            d.costMs(), d.phongCostMs(), d.imagesDrawn, d.decideMs);
    std::size_t chosenWidth = 12; // the longest chosen name, for the column
    for (const choice::PrimitiveDecision& p : d.primitives)
        chosenWidth = std::max(chosenWidth, p.choice().name().size());
    out << fmt::format("{:<24} {:>9} {:>9} {:>9}  {:<{}} {:>9} {:>8}  {}\n", "primitive",
                       "triangles", "drawn", "pixels", "chosen", chosenWidth,
                       predicted ? "bound" : "largest", "cost ms",
                       predicted ? "tried (bound in steps, * within budget, predicted ms)"
                                 : "tried (largest step, * within budget, predicted ms)");
    for (const choice::PrimitiveDecision& p : d.primitives) {
        std::string tried;
        for (const choice::Candidate& c : p.candidates)
            tried += fmt::format("{}{} {}{} {:.3f} ms", tried.empty() ? "" : ", ", c.name(),
                                 predicted ? boundText(c.bound) : std::to_string(c.largest),
                                 c.withinBudget ? "*" : "", c.costMs);
        const choice::Candidate& chosen = p.choice();
        out << fmt::format(
            "{:<24} {:>9} {:>9} {:>9}  {:<{}} {:>9} {:>8.3f}  {}\n", primitiveName(p),
            p.trianglesBefore, chosen.triangles, p.pixels, chosen.name(), chosenWidth,
            predicted ? boundText(chosen.bound) : std::to_string(p.largest), chosen.costMs, tried);
    }
    for (const choice::PrimitiveDecision& p : d.primitives)
        if (const choice::SimplifiedBlocks& b = p.choice().blocks; b.largest > 0)
            out << primitiveName(p) << ": " << blocksText(b) << "\n";
    if (predicted)
        out << "pixels: the front faces' screen area, at most the image's; a bound below E keeps "
               "every pixel within E\n";
    else
        out << fmt::format(
            "pixels covered in only one of the chosen and the phong image: {} of {} ({}, at most "
            "{:.2f}%)\n",
            d.coveredInOneOnly, d.imagePixels, percentOf(d.coveredInOneOnly, d.imagePixels),
            100.0 * choice::kCoverageTolerance);
    if (d.frameMs >= 0.0)
        out << fmt::format(
            "frame predicted {:.3f} ms, in phong {:.3f} ms ({:.2f}x); cost model: {}\n", d.frameMs,
            d.phongFrameMs, d.frameMs > 0.0 ? d.phongFrameMs / d.frameMs : 1.0,
            printable(d.costModel));
}

void printVerification(const Verification& v, const choice::AutoDecision& d, BackendKind backend,
                       std::ostream& out) {
    const std::string on = render::toString(backend);
    int largest = 0;
    int over = 0;
    for (std::size_t i = 0; i < v.primitives.size(); ++i) {
        largest = std::max(largest, v.primitives[i].largest);
        if (v.primitives[i].largest > v.budget) {
            ++over;
            out << fmt::format(
                "verify: primitive {} ({}) is {} steps from phong on {}, over the budget of {}\n",
                primitiveName(d.primitives[i]), d.primitives[i].choice().name(),
                v.primitives[i].largest, on, v.budget);
        }
    }
    for (std::size_t i : v.aboveBound(d))
        out << fmt::format("verify: primitive {} ({}) is {} steps from phong on {}, above its "
                           "predicted bound of {}\n",
                           primitiveName(d.primitives[i]), d.primitives[i].choice().name(),
                           v.primitives[i].largest, on, boundText(d.primitives[i].choice().bound));
    if (over == 0)
        out << fmt::format("verify: every primitive within {} steps of phong on {} (largest {})\n",
                           v.budget, on, largest);
    else
        out << fmt::format("verify: {} of {} primitives over budget\n", over, v.primitives.size());
    if (!v.oracle) return;
    // The prediction against the oracle: per primitive where they differ, then the totals.
    const choice::AutoDecision& o = *v.oracle;
    int differ = 0;
    for (std::size_t i = 0; i < d.primitives.size() && i < o.primitives.size(); ++i) {
        const choice::Candidate& mine = d.primitives[i].choice();
        const choice::Candidate& theirs = o.primitives[i].choice();
        if (mine.name() == theirs.name() && mine.triangles == theirs.triangles) continue;
        ++differ;
        out << fmt::format("verify: primitive {}: predicted {} ({} triangles, bound {}, measured "
                           "{}), oracle {} ({} "
                           "triangles, measured {})\n",
                           primitiveName(d.primitives[i]), mine.name(), mine.triangles,
                           boundText(mine.bound), v.primitives[i].largest, theirs.name(),
                           theirs.triangles, o.primitives[i].largest);
    }
    out << fmt::format("verify: predicted {} at {:.3f} ms in {:.2f} ms; the oracle chose {} at "
                       "{:.3f} ms ({:.2f}x) "
                       "in {:.1f} ms ({} images); {} of {} primitives chosen alike\n",
                       d.mix(), d.costMs(), d.decideMs, o.mix(), o.costMs(),
                       o.costMs() > 0.0 ? d.costMs() / o.costMs() : 1.0, o.decideMs, o.imagesDrawn,
                       d.primitives.size() - static_cast<std::size_t>(differ), d.primitives.size());
}

// A simplified drawing's blocks (choice/candidate.h), null for any other drawing.
nlohmann::json blocksJson(const choice::SimplifiedBlocks& b) {
    if (b.largest == 0) return nullptr;
    if (b.patches) {
        nlohmann::json byLevel = nlohmann::json::array(); // patches drawn at each level
        for (std::size_t i = 0; i < kPatchLevelCount; ++i)
            byLevel.push_back(b.coarse[i]);
        return {{"patches", b.cells},
                {"patches_simplified", b.cellsCoarse},
                {"patches_by_level", byLevel},
                {"coarsest_level", b.largest},
                {"patches_kept_at_contours", b.atContours},
                {"patches_kept_near_sheets", b.nearSheets},
                {"patches_kept_over_budget", b.overBudget}};
    }
    nlohmann::json bySize = nlohmann::json::object(); // "8": blocks of 8 x 8 cells drawn coarse
    for (std::size_t i = 0; i < b.coarse.size(); ++i)
        bySize[std::to_string(choice::kSimplifiedBlockSizes[i])] = b.coarse[i];
    return {{"largest", b.largest},
            {"coarse_blocks", bySize},
            {"cells", b.cells},
            {"cells_coarse", b.cellsCoarse},
            {"cells_kept_at_contours", b.atContours},
            {"cells_kept_near_sheets", b.nearSheets},
            {"cells_kept_over_budget", b.overBudget}};
}

nlohmann::json decisionJson(const choice::AutoDecision& d, BackendKind backend) {
    nlohmann::json primitives = nlohmann::json::array();
    const bool costed = d.budget > 0; // E = 0 measures and predicts nothing: no pixels, no costs
    const auto largest = [&](int value) {
        return d.predicted || !costed ? nlohmann::json() : nlohmann::json(value);
    };
    for (const choice::PrimitiveDecision& p : d.primitives) {
        nlohmann::json candidates = nlohmann::json::array();
        for (const choice::Candidate& c : p.candidates)
            candidates.push_back(
                {{"drawing", c.name()},
                 {"mode", toString(c.drawing.mode)},
                 {"triangles", c.triangles},
                 {"largest", largest(c.largest)},
                 {"bound", boundJson(c.bound)},
                 {"covered_in_one_only",
                  d.predicted ? nlohmann::json() : nlohmann::json(c.coveredInOneOnly)},
                 {"cost_ms", costed ? nlohmann::json(c.costMs) : nlohmann::json()},
                 {"within_budget", c.withinBudget},
                 {"blocks", blocksJson(c.blocks)}});
        primitives.push_back(
            {{"instance", p.instance},
             {"mesh", p.mesh},
             {"triangles", p.trianglesBefore},
             {"triangles_drawn", p.choice().triangles},
             {"pixels", costed ? nlohmann::json(p.pixels) : nlohmann::json()},
             {"chosen", p.choice().name()},
             {"mode", toString(p.choice().drawing.mode)},
             {"largest", largest(p.largest)},
             {"bound", boundJson(p.choice().bound)},
             {"covered_in_one_only",
              d.predicted ? nlohmann::json() : nlohmann::json(p.coveredInOneOnly)},
             {"cost_ms", costed ? nlohmann::json(p.choice().costMs) : nlohmann::json()},
             {"blocks", blocksJson(p.choice().blocks)},
             {"candidates", candidates}});
    }
    return {{"backend", render::toString(backend)},
            {"max_error", d.budget},
            {"decided_by", d.predicted ? "prediction" : "oracle"},
            {"decide_ms", d.decideMs},
            {"mix", d.mix()},
            {"cost_ms", costed ? nlohmann::json(d.costMs()) : nlohmann::json()},
            {"phong_cost_ms", costed ? nlohmann::json(d.phongCostMs()) : nlohmann::json()},
            {"frame_ms", d.frameMs >= 0.0 ? nlohmann::json(d.frameMs) : nlohmann::json()},
            {"phong_frame_ms",
             d.phongFrameMs >= 0.0 ? nlohmann::json(d.phongFrameMs) : nlohmann::json()},
            {"cost_model", d.costModel},
            {"images_drawn", d.imagesDrawn},
            {"image_pixels", d.imagePixels},
            {"covered_in_one_only",
             d.predicted ? nlohmann::json() : nlohmann::json(d.coveredInOneOnly)},
            {"primitives", primitives}};
}

nlohmann::json verificationJson(const Verification& v, const choice::AutoDecision& d,
                                BackendKind backend) {
    const std::vector<std::size_t> above = v.aboveBound(d);
    nlohmann::json primitives = nlohmann::json::array();
    for (std::size_t i = 0; i < v.primitives.size(); ++i) {
        nlohmann::json p = {{"instance", i},
                            {"largest", v.primitives[i].largest},
                            {"pixels", v.primitives[i].pixels},
                            {"covered_in_one_only", v.primitives[i].coveredInOneOnly},
                            {"within_budget", v.primitives[i].largest <= v.budget}};
        if (d.predicted) {
            p["bound"] = boundJson(d.primitives[i].choice().bound);
            p["within_bound"] = std::find(above.begin(), above.end(), i) == above.end();
        }
        if (v.oracle) {
            const choice::PrimitiveDecision& o = v.oracle->primitives[i];
            p["oracle"] = {{"chosen", o.choice().name()},
                           {"triangles_drawn", o.choice().triangles},
                           {"largest", o.largest},
                           {"cost_ms", o.choice().costMs}};
        }
        primitives.push_back(std::move(p));
    }
    nlohmann::json out = {{"backend", render::toString(backend)},
                          {"max_error", v.budget},
                          {"within_budget", v.withinBudget()},
                          {"primitives", primitives}};
    if (d.predicted) out["within_bound"] = above.empty();
    if (v.oracle)
        out["oracle"] = {{"mix", v.oracle->mix()},
                         {"cost_ms", v.oracle->costMs()},
                         {"decide_ms", v.oracle->decideMs},
                         {"images_drawn", v.oracle->imagesDrawn}};
    return out;
}

} // namespace shadelab::cli
