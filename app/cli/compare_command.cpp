// shadelab compare: render a scene on a GPU backend and on the CPU reference (or another
// backend) and compare the two images.
#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/auto_drawing.h"
#include "cli/commands.h"
#include "cli/compare_options.h"
#include "cli/option_lists.h"
#include "cli/render_options.h"
#include "core/error.h"
#include "core/image_io.h"
#include "ref/color_output.h"

namespace shadelab::cli {
namespace {

struct CompareCommand {
    RenderOptions options;
    std::string mode = "phong";
    std::string against = "cpu";
    CompareOptions compare;
    std::optional<std::string> save;
    AutoOptions autoOptions;

    int run() const {
        RenderSettings settings = toSettings(options);
        const CompareThresholds thresholds = toThresholds(compare);
        if (options.backend == against)
            throw Error("--against {}: compares {} with itself; pick another backend", against,
                        options.backend);
        const BackendKind againstKind = render::parseBackendName(against, "--against");
        const bool autoMode = mode == "auto";
        checkAutoOptions(autoOptions, autoMode, options, {toBackend(options), againstKind});
        const BackendOptions backendOptions =
            toBackendOptions(options, {toBackend(options), againstKind});
        const Scene scene = loadScene(options);
        if (autoMode) return runAuto(scene, settings, thresholds, againstKind, backendOptions);
        auto first = render::makeSceneRenderer(toBackend(options), scene, backendOptions);
        auto second = render::makeSceneRenderer(againstKind, scene, backendOptions);
        // The clear colour as both sides store it (llvmpipe's unorm8 rounding, which the
        // reference reproduces): what "nothing drawn" looks like, for the coverage counts.
        const Rgba8 background = ref::writeColor(settings.background);
        const std::vector<ShadingMode> modes = parseModes(mode);
        int exitCode = kExitOk;
        FileSet outputs; // every image of the run lands together, after the last comparison
        std::ostringstream report; // printed once they have
        // Which driver drew each side (two Mesa drivers may be compared in one command).
        if (!compare.json)
            report << "drawn by: " << first->description() << "; against: " << second->description()
                   << '\n';
        for (ShadingMode m : modes) {
            settings.mode = m;
            const Frame frame = resolveFrame(scene, settings);
            const Image a = first->render(frame);
            const Image b = second->render(frame);
            const CompareResult result = compareImages(a, b, thresholds, background);
            CompareOptions perMode = compare;
            if (compare.heatmap && modes.size() > 1)
                perMode.heatmap = withSuffix(*compare.heatmap, toString(m));
            if (!compare.json)
                report << toString(m) << ": " << options.backend << " against " << against << '\n';
            if (save) {
                for (const auto& [backend, image] :
                     {std::pair{options.backend, &a}, std::pair{against, &b}}) {
                    std::string name = backend; // egl:softpipe is saved as egl-softpipe
                    std::replace(name.begin(), name.end(), ':', '-');
                    const std::string path =
                        withSuffix(*save, std::string(toString(m)) + "-" + name);
                    outputs.stage(path, encodePng(*image, path));
                }
            }
            if (reportComparison(result, perMode, a, b, background, outputs, report) != kExitOk)
                exitCode = kExitFailed;
        }
        outputs.commit();
        std::cout << report.str();
        return exitCode;
    }

    // --mode auto: the choice is made on the first backend, and both draw it (--against keeps
    // its meaning); --verify checks it against Phong on the first backend.
    int runAuto(const Scene& scene, RenderSettings settings, const CompareThresholds& thresholds,
                BackendKind againstKind, const BackendOptions& backendOptions) const {
        const BackendKind firstKind = toBackend(options);
        render::GpuContexts contexts;
        settings.mode = ShadingMode::Phong;
        const Frame phongFrame = resolveFrame(scene, settings);
        const AutoDrawing drawing =
            makeAutoDrawing(scene, phongFrame, autoOptions, firstKind, backendOptions, contexts);
        const Image a =
            render::makeSceneRenderer(firstKind, drawing.scene, backendOptions, &contexts)
                ->render(drawing.frame);
        const Image b =
            render::makeSceneRenderer(againstKind, drawing.scene, backendOptions, &contexts)
                ->render(drawing.frame);
        const Rgba8 background = ref::writeColor(settings.background);
        const CompareResult result = compareImages(a, b, thresholds, background);
        FileSet outputs;
        std::ostringstream report;
        if (save)
            for (const auto& [backend, image] :
                 {std::pair{options.backend, &a}, std::pair{against, &b}}) {
                const std::string path = withSuffix(*save, "auto-" + backend);
                outputs.stage(path, encodePng(*image, path));
            }
        std::optional<Verification> verification;
        if (autoOptions.verify)
            verification = verifyDrawings(scene, phongFrame, drawing.decision, firstKind,
                                          backendOptions, contexts);
        int exitCode = kExitOk;
        if (compare.json) {
            std::ostringstream comparison;
            if (reportComparison(result, compare, a, b, background, outputs, comparison) != kExitOk)
                exitCode = kExitFailed;
            nlohmann::json document = nlohmann::json::parse(comparison.str());
            document["auto"] = decisionJson(drawing.decision, firstKind);
            if (verification)
                document["verify"] = verificationJson(*verification, drawing.decision, firstKind);
            report << document.dump(2) << '\n';
        } else {
            report << "auto: " << options.backend << " against " << against << '\n';
            if (reportComparison(result, compare, a, b, background, outputs, report) != kExitOk)
                exitCode = kExitFailed;
            if (autoOptions.explain) printExplanation(drawing.decision, firstKind, report);
            if (verification) printVerification(*verification, drawing.decision, firstKind, report);
        }
        if (verification && !verification->withinBudget()) exitCode = kExitFailed;
        outputs.commit();
        std::cout << report.str();
        return exitCode;
    }

    static std::string withSuffix(const std::string& path, const std::string& suffix) {
        const auto dot = path.rfind('.');
        const auto slash = path.rfind('/');
        if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
            return path + "-" + suffix + ".png";
        return path.substr(0, dot) + "-" + suffix + path.substr(dot);
    }
};

} // namespace

Command addCompareCommand(CLI::App& app) {
    auto command = std::make_shared<CompareCommand>();
    CLI::App* sub = app.add_subcommand(
        "compare", "render on a GPU backend and on the CPU reference, compare the images; exit 0 "
                   "within tolerance, 1 over it, 2 on error");
    addModeOption(*sub, command->mode);
    addRenderOptions(
        *sub, command->options, DrawTarget::Headless,
        "the first renderer: egl, egl:llvmpipe, egl:softpipe, egl:zink, osmesa, cpu or exact");
    sub->add_option("--against", command->against, "the second renderer, any of --backend's")
        ->check(oneOf(render::backendNames()))
        ->capture_default_str();
    sub->add_option("--save", command->save,
                    "also write both images, as SAVE-MODE-BACKEND.png (SAVE ends in .png)")
        ->type_name("FILE");
    addAutoOptions(*sub, command->autoOptions);
    addCompareOptions(*sub, command->compare, rendererAgreementThresholds());
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
