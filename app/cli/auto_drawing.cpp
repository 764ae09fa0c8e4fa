#include "cli/auto_drawing.h"

#include <fmt/format.h>

#include "core/error.h"

namespace shadelab::cli {
namespace {

choice::DrawScene drawOn(BackendKind backend, const BackendOptions& options, render::GpuContexts& contexts) {
    return [backend, &options, &contexts](const Scene& scene, const Frame& frame) {
        return render::makeSceneRenderer(backend, scene, options, &contexts)->render(frame);
    };
}

std::string primitiveName(const choice::PrimitiveDecision& p) {
    return p.mesh.empty() ? fmt::format("{}", p.instance) : fmt::format("{} {}", p.instance, p.mesh);
}

// "2 phong, 5 gouraud x4, 1 flat": the choices by how many primitives took each.
std::string mix(const choice::AutoDecision& decision) {
    std::vector<std::pair<std::string, int>> counts;
    for (const choice::PrimitiveDecision& p : decision.primitives) {
        const std::string name = p.choice().name();
        auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == name; });
        if (it == counts.end()) counts.emplace_back(name, 1);
        else ++it->second;
    }
    std::string text;
    for (const auto& [name, count] : counts) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", count, name);
    return text;
}

} // namespace

void addAutoOptions(CLI::App& command, AutoOptions& o) {
    command.add_option("--max-error", o.maxError,
                       fmt::format("with --mode auto: the error budget E, in 8-bit steps from Phong on the "
                                   "same backend (0: Phong itself; default {})",
                                   kDefaultMaxError));
    command.add_flag("--explain", o.explain,
                     "with --mode auto: print the decision per primitive (what was tried, what was chosen)");
    command.add_flag("--verify", o.verify,
                     "with --mode auto: measure the chosen drawings against Phong on the same backend, per "
                     "primitive; exit 1 over budget");
}

void checkAutoOptions(const AutoOptions& o, bool autoMode, const RenderOptions& render,
                      const std::vector<BackendKind>& drawnBy) {
    if (!autoMode) {
        if (o.maxError) throw Error("--max-error {}: only --mode auto takes an error budget", *o.maxError);
        if (o.explain) throw Error("--explain: only --mode auto has a decision to explain");
        if (o.verify) throw Error("--verify: only --mode auto has a choice to verify");
        return;
    }
    if (o.maxError && (*o.maxError < 0 || *o.maxError > 255))
        throw Error("--max-error {}: must be between 0 and 255 (8-bit steps)", *o.maxError);
    for (BackendKind backend : drawnBy)
        if (backend == BackendKind::Exact)
            throw Error("--mode auto: the exact backend ray-casts the surfaces and draws no candidates; "
                        "choose on egl, osmesa or cpu");
    // The budget is measured against Phong at highp (the cpu backend: float or double), and a
    // mediump drawing is not one of the candidates.
    if (render.precision == "mediump")
        throw Error("--mode auto: the budget is measured against Phong at highp, and --precision mediump "
                    "is not a candidate; leave --precision at highp");
    if (render.referencePrecision && *render.referencePrecision == "half")
        throw Error("--mode auto: the budget is measured against Phong at highp, and --reference-precision "
                    "half is mediump's emulation; use double or float");
    if (render.interpolation == "screen")
        throw Error("--mode auto: with --interpolation screen no candidate converges to Phong (each "
                    "is distorted differently); use --interpolation perspective");
}

AutoDrawing chooseDrawings(const Scene& scene, const Frame& phongFrame, const AutoOptions& o, BackendKind backend,
                           const BackendOptions& backendOptions, render::GpuContexts& contexts) {
    AutoDrawing drawing;
    drawing.decision = choice::chooseDrawings(scene, phongFrame, o.maxError.value_or(kDefaultMaxError),
                                              choice::measuredCostModel(render::toString(backend)),
                                              drawOn(backend, backendOptions, contexts));
    drawing.frame = phongFrame;
    drawing.scene = withChoices(scene, drawing.frame, drawing.decision.choices());
    return drawing;
}

bool Verification::withinBudget() const {
    for (const choice::Measurement& m : primitives)
        if (m.largest > budget) return false;
    return true;
}

Verification verifyDrawings(const Scene& scene, const Frame& phongFrame, const choice::AutoDecision& decision,
                            BackendKind backend, const BackendOptions& backendOptions, render::GpuContexts& contexts) {
    const choice::DrawScene draw = drawOn(backend, backendOptions, contexts);
    const choice::PhongReference reference = choice::phongReference(scene, phongFrame, draw);
    Verification v;
    v.budget = decision.budget;
    v.primitives = choice::measureAll(scene, phongFrame, decision.choices(), reference, draw);
    return v;
}

void printExplanation(const choice::AutoDecision& d, BackendKind backend, std::ostream& out) {
    if (d.imagesDrawn == 0) { // E = 0
        out << fmt::format("auto, within 0 steps of phong on {}: {} ({} primitives); E = 0 is phong itself, "
                           "nothing drawn to decide\n",
                           render::toString(backend), mix(d), d.primitives.size());
        return;
    }
    out << fmt::format("auto, within {} steps of phong on {}: {} ({} primitives); cost {:.3f} ms, phong {:.3f} ms; "
                       "{} images drawn to decide\n",
                       d.budget, render::toString(backend), mix(d), d.primitives.size(), d.costMs(), d.phongCostMs(),
                       d.imagesDrawn);
    out << fmt::format("{:<24} {:>9} {:>9} {:>9}  {:<12} {:>7} {:>8}  {}\n", "primitive", "triangles", "drawn",
                       "pixels", "chosen", "largest", "cost ms", "tried (largest step, * within budget)");
    for (const choice::PrimitiveDecision& p : d.primitives) {
        std::string tried;
        for (const choice::Candidate& c : p.candidates)
            tried += fmt::format("{}{} {}{}", tried.empty() ? "" : ", ", c.name(), c.largest, c.withinBudget ? "*" : "");
        const choice::Candidate& chosen = p.choice();
        out << fmt::format("{:<24} {:>9} {:>9} {:>9}  {:<12} {:>7} {:>8.3f}  {}\n", primitiveName(p),
                           p.trianglesBefore, chosen.triangles, p.pixels, chosen.name(), p.largest, chosen.costMs,
                           tried);
    }
    out << fmt::format("pixels covered in only one of the chosen and the phong image: {} of {} ({:.4f}%, at most "
                       "{:.2f}%)\n",
                       d.coveredInOneOnly, d.imagePixels,
                       d.imagePixels ? 100.0 * static_cast<double>(d.coveredInOneOnly) / static_cast<double>(d.imagePixels) : 0.0,
                       100.0 * choice::kCoverageTolerance);
}

void printVerification(const Verification& v, const choice::AutoDecision& d, BackendKind backend, std::ostream& out) {
    int largest = 0;
    int over = 0;
    for (std::size_t i = 0; i < v.primitives.size(); ++i) {
        largest = std::max(largest, v.primitives[i].largest);
        if (v.primitives[i].largest > v.budget) {
            ++over;
            out << fmt::format("verify: primitive {} ({}) is {} steps from phong on {}, over the budget of {}\n",
                               primitiveName(d.primitives[i]), d.primitives[i].choice().name(),
                               v.primitives[i].largest, render::toString(backend), v.budget);
        }
    }
    if (over == 0)
        out << fmt::format("verify: every primitive within {} steps of phong on {} (largest {})\n", v.budget,
                           render::toString(backend), largest);
    else
        out << fmt::format("verify: {} of {} primitives over budget\n", over, v.primitives.size());
}

nlohmann::json decisionJson(const choice::AutoDecision& d, BackendKind backend) {
    nlohmann::json primitives = nlohmann::json::array();
    for (const choice::PrimitiveDecision& p : d.primitives) {
        nlohmann::json candidates = nlohmann::json::array();
        for (const choice::Candidate& c : p.candidates)
            candidates.push_back({{"drawing", c.name()},
                                  {"mode", toString(c.drawing.mode)},
                                  {"triangles", c.triangles},
                                  {"largest", c.largest},
                                  {"covered_in_one_only", c.coveredInOneOnly},
                                  {"cost_ms", c.costMs},
                                  {"within_budget", c.withinBudget}});
        primitives.push_back({{"instance", p.instance},
                              {"mesh", p.mesh},
                              {"triangles", p.trianglesBefore},
                              {"triangles_drawn", p.choice().triangles},
                              {"pixels", p.pixels},
                              {"chosen", p.choice().name()},
                              {"mode", toString(p.choice().drawing.mode)},
                              {"largest", p.largest},
                              {"covered_in_one_only", p.coveredInOneOnly},
                              {"cost_ms", p.choice().costMs},
                              {"candidates", candidates}});
    }
    const bool measured = d.imagesDrawn > 0; // E = 0 measures nothing: no pixels, no costs
    if (!measured)
        for (nlohmann::json& p : primitives) {
            p["pixels"] = nullptr;
            p["cost_ms"] = nullptr;
            for (nlohmann::json& c : p["candidates"]) c["cost_ms"] = nullptr;
        }
    return {{"backend", render::toString(backend)},
            {"max_error", d.budget},
            {"mix", mix(d)},
            {"cost_ms", measured ? nlohmann::json(d.costMs()) : nlohmann::json()},
            {"phong_cost_ms", measured ? nlohmann::json(d.phongCostMs()) : nlohmann::json()},
            {"images_drawn", d.imagesDrawn},
            {"image_pixels", d.imagePixels},
            {"covered_in_one_only", d.coveredInOneOnly},
            {"primitives", primitives}};
}

nlohmann::json verificationJson(const Verification& v, BackendKind backend) {
    nlohmann::json primitives = nlohmann::json::array();
    for (std::size_t i = 0; i < v.primitives.size(); ++i)
        primitives.push_back({{"instance", i},
                              {"largest", v.primitives[i].largest},
                              {"pixels", v.primitives[i].pixels},
                              {"covered_in_one_only", v.primitives[i].coveredInOneOnly},
                              {"within_budget", v.primitives[i].largest <= v.budget}});
    return {{"backend", render::toString(backend)},
            {"max_error", v.budget},
            {"within_budget", v.withinBudget()},
            {"primitives", primitives}};
}

} // namespace shadelab::cli
