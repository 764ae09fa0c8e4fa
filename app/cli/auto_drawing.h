#pragma once
// `--mode auto` on the command line (render, compare; docs/auto.md): its options, the choice
// made on the backend that draws, and the decision printed as a table (--explain) or JSON.
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "choice/auto_choice.h"
#include "choice/cost_file.h"
#include "cli/render_options.h"

namespace shadelab::cli {

struct AutoOptions {
    std::optional<int> maxError; // --max-error E (default 2)
    bool explain = false;        // --explain
    bool verify = false;         // --verify
    bool oracle = false; // --oracle: choose by drawing and measuring instead of by the bound
};

inline constexpr int kDefaultMaxError = 2;

void addAutoOptions(CLI::App& command, AutoOptions& options);

// Refuses the auto options without --mode auto, and --mode auto where it cannot choose (the
// exact backend, --interpolation screen), each in one line naming the option. `drawnBy`: the
// backends the command draws with.
void checkAutoOptions(const AutoOptions& options, bool autoMode, const RenderOptions& render,
                      const std::vector<BackendKind>& drawnBy);

// The scene and frame that draw the choice, and the decision.
struct AutoDrawing {
    choice::AutoDecision decision;
    Scene scene;
    Frame frame;
};
// The cost model auto decides with on `backend`: the calibrated one where it fits its driver
// (choice/cost_file.h), else the shipped one.
const choice::ChosenCostModel& costModelOf(BackendKind backend, render::GpuContexts& contexts);

// The choice of `options` on `backend` (predicted, or drawn with --oracle), timed and priced,
// and the scene that draws it.
AutoDrawing makeAutoDrawing(const Scene& scene, const Frame& phongFrame, const AutoOptions& options,
                            BackendKind backend, const BackendOptions& backendOptions,
                            render::GpuContexts& contexts);

// --verify: the chosen drawings against a fresh Phong image of the same backend, per primitive;
// for a predicted choice also the oracle's (the measured choice), so that the prediction is
// reported against what drawing would have chosen.
struct Verification {
    std::vector<choice::Measurement> primitives;
    int budget = 0;
    std::optional<choice::AutoDecision>
        oracle; // a predicted decision's measured counterpart (E > 0)
    bool withinBudget() const;
    // Primitives whose measured difference is above their predicted bound (the bound broken).
    std::vector<std::size_t> aboveBound(const choice::AutoDecision& decision) const;
};
Verification verifyDrawings(const Scene& scene, const Frame& phongFrame,
                            const choice::AutoDecision& decision, BackendKind backend,
                            const BackendOptions& backendOptions, render::GpuContexts& contexts);

void printExplanation(const choice::AutoDecision& decision, BackendKind backend, std::ostream& out);
void printVerification(const Verification& verification, const choice::AutoDecision& decision,
                       BackendKind backend, std::ostream& out);
nlohmann::json decisionJson(const choice::AutoDecision& decision, BackendKind backend);
nlohmann::json verificationJson(const Verification& verification,
                                const choice::AutoDecision& decision, BackendKind backend);

} // namespace shadelab::cli
