// shadelab render: draw a scene with one or all three shading modes, or the choice of
// --mode auto, write PNGs.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/auto_drawing.h"
#include "cli/commands.h"
#include "cli/render_options.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_io.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

struct RenderCommand {
    RenderOptions options;
    std::string output;
    std::string mode = "phong";
    AutoOptions autoOptions;
    bool json = false;

    // What a run drew (every image before any is written: a failure leaves no partial set
    // behind), its exit code, and what it prints.
    struct Rendered {
        std::vector<std::pair<fs::path, Image>> images;
        int exitCode = kExitOk;
        nlohmann::json document;
        std::ostringstream report; // printed once the files have landed
    };

    int run() const;
    void renderAuto(const Scene& scene, RenderSettings settings, BackendKind backend,
                    const BackendOptions& backendOptions, const fs::path& outputPath,
                    Rendered& rendered) const;
    void renderModes(const Scene& scene, RenderSettings settings, BackendKind backend,
                     const BackendOptions& backendOptions, const fs::path& outputPath,
                     Rendered& rendered) const;
    int printWritten(const Rendered& rendered) const;
};

// --mode all writes OUT-flat.png, OUT-gouraud.png and OUT-phong.png beside OUT.png.
fs::path outputFor(const fs::path& output, ShadingMode mode, bool all) {
    if (!all) return output;
    fs::path named = output;
    named.replace_filename(output.stem().string() + "-" + toString(mode) +
                           output.extension().string());
    return named;
}

int RenderCommand::run() const {
    const RenderSettings settings = toSettings(options);
    const fs::path outputPath(output);
    if (outputPath.extension() != ".png" && outputPath.extension() != ".PNG")
        throw Error("-o {}: the output must be a .png file", output);
    const bool autoMode = mode == "auto";
    if (json && !autoMode) throw Error("--json: only --mode auto has a decision to print");
    const BackendKind backend = toBackend(options);
    checkAutoOptions(autoOptions, autoMode, options, {backend});
    const BackendOptions backendOptions = toBackendOptions(options, {backend});
    const Scene scene = loadScene(options);

    Rendered rendered;
    if (autoMode)
        renderAuto(scene, settings, backend, backendOptions, outputPath, rendered);
    else
        renderModes(scene, settings, backend, backendOptions, outputPath, rendered);
    // All land or none do: every file is complete on disk before the first replaces its target.
    FileSet files;
    for (const auto& [path, image] : rendered.images)
        files.stage(path, encodePng(image, path.string()));
    files.commit();
    return printWritten(rendered);
}

// --mode auto: the choice drawn, its decision (--json, --explain) and --verify's measurement.
void RenderCommand::renderAuto(const Scene& scene, RenderSettings settings, BackendKind backend,
                               const BackendOptions& backendOptions, const fs::path& outputPath,
                               Rendered& rendered) const {
    render::GpuContexts contexts;
    settings.mode = ShadingMode::Phong;
    const Frame phongFrame = resolveFrame(scene, settings);
    const AutoDrawing drawing =
        makeAutoDrawing(scene, phongFrame, autoOptions, backend, backendOptions, contexts);
    rendered.images.emplace_back(
        outputPath, render::makeSceneRenderer(backend, drawing.scene, backendOptions, &contexts)
                        ->render(drawing.frame));
    if (json) rendered.document["auto"] = decisionJson(drawing.decision, backend);
    if (autoOptions.explain && !json) printExplanation(drawing.decision, backend, rendered.report);
    if (autoOptions.verify) {
        const Verification v =
            verifyDrawings(scene, phongFrame, drawing.decision, backend, backendOptions, contexts);
        if (json)
            rendered.document["verify"] = verificationJson(v, drawing.decision, backend);
        else
            printVerification(v, drawing.decision, backend, rendered.report);
        if (!v.withinBudget()) rendered.exitCode = kExitFailed;
    }
}

// flat, gouraud, phong or all: one renderer draws each mode.
void RenderCommand::renderModes(const Scene& scene, RenderSettings settings, BackendKind backend,
                                const BackendOptions& backendOptions, const fs::path& outputPath,
                                Rendered& rendered) const {
    auto renderer = render::makeSceneRenderer(backend, scene, backendOptions);
    for (ShadingMode m : parseModes(mode)) {
        settings.mode = m;
        rendered.images.emplace_back(outputFor(outputPath, m, mode == "all"),
                                     renderer->render(resolveFrame(scene, settings)));
    }
}

// The files written and the report, or (--json) one document; the run's exit code.
int RenderCommand::printWritten(const Rendered& rendered) const {
    if (json) {
        nlohmann::json document = rendered.document;
        document["wrote"] = nlohmann::json::array();
        for (const auto& [path, image] : rendered.images)
            document["wrote"].push_back(path.string());
        std::cout << document.dump(2) << '\n';
        return rendered.exitCode;
    }
    for (const auto& [path, image] : rendered.images)
        std::cout << "wrote " << path.string() << '\n';
    std::cout << rendered.report.str();
    return rendered.exitCode;
}

} // namespace

Command addRenderCommand(CLI::App& app) {
    auto command = std::make_shared<RenderCommand>();
    CLI::App* sub =
        app.add_subcommand("render", "render a glTF model (or the built-in sphere) to PNG");
    sub->add_option("-o,--output", command->output,
                    "output PNG; with --mode all, OUT-MODE.png each")
        ->type_name("FILE")
        ->required();
    addModeOption(*sub, command->mode);
    addAutoOptions(*sub, command->autoOptions);
    sub->add_flag(
        "--json", command->json,
        "with --mode auto: print the decision (and --verify's result) as one JSON object");
    addRenderOptions(*sub, command->options, DrawTarget::Headless);
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
