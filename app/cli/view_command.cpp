// shadelab view: the interactive window (app/viewer/), with the render options of `render`.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/auto_drawing.h"
#include "cli/commands.h"
#include "cli/option_lists.h"
#include "cli/render_options.h"
#include "core/error.h"
#include "viewer/keys.h"
#include "viewer/viewer.h"

namespace shadelab::cli {
namespace {

struct ViewCommand {
    RenderOptions options;
    std::string mode = "phong";
    std::optional<int> frames;
    std::optional<std::string> keys;
    std::optional<int> maxError; // auto's budget at the start; A uses it whatever --mode is
    viewer::ViewerOptions viewerOptions;
    std::optional<std::string> backend;
    std::optional<std::string> panes;

    int run();
};

int ViewCommand::run() {
    // Everything that can fail on the user's input fails here, before a window opens. (View
    // has no --samples, --reference-precision or --depth: it draws through its window's GLES
    // context, with a 24-bit depth buffer; --backend names that context's EGL driver.)
    if (frames && *frames <= 0) throw Error("--frames {}: must be at least 1", *frames);
    if (viewerOptions.frameTimesPath && !frames)
        throw Error("--frame-times {}: only --frames measures frame times",
                    *viewerOptions.frameTimesPath);
    viewerOptions.startInAuto = mode == "auto";
    if (maxError && (*maxError < 0 || *maxError > 255))
        throw Error("--max-error {}: must be between 0 and 255 (8-bit steps)", *maxError);
    // --mode auto's own refusals, as render's (the window draws on its own context: no backend).
    if (viewerOptions.startInAuto) checkAutoOptions(AutoOptions{maxError}, true, options, {});
    viewerOptions.budget = maxError.value_or(kDefaultMaxError);
    viewerOptions.settings = toSettings(options);
    viewerOptions.settings.mode =
        viewerOptions.startInAuto ? ShadingMode::Phong : parseModes(mode).front();
    viewerOptions.frames = frames;
    if (backend) {
        const render::BackendKind kind = render::parseBackendName(*backend, "--backend");
        viewerOptions.eglDriver = render::glDriverOf(kind);
        viewerOptions.costModel = *backend;
    }
    if (keys) viewerOptions.scriptedKeys = viewer::parseKeyList(*keys);
    if (panes) {
        if (viewerOptions.startInAuto)
            throw Error("--panes {}: the panes show their own modes; auto draws the whole window "
                        "(give --mode flat, gouraud or phong)",
                        *panes);
        for (const std::string& name : splitList(*panes)) {
            if (name != "flat" && name != "gouraud" && name != "phong" && name != "auto")
                throw Error("--panes {}: '{}' is not one of flat, gouraud, phong or auto", *panes,
                            name);
            // An auto pane is asked about its Phong frame, and draws its choice.
            viewerOptions.panes.push_back(parseModes(name == "auto" ? "phong" : name).front());
            viewerOptions.autoPanes.push_back(name == "auto");
        }
        // An auto pane's own refusals, as --mode auto's.
        if (std::find(viewerOptions.autoPanes.begin(), viewerOptions.autoPanes.end(), true) !=
            viewerOptions.autoPanes.end())
            checkAutoOptions(AutoOptions{maxError}, true, options, {});
        if (viewerOptions.panes.empty() || viewerOptions.panes.size() > 6)
            throw Error("--panes {}: give 1 to 6 modes, e.g. flat,gouraud,phong", *panes);
    }
    viewerOptions.procedural = options.procedural.value_or("");
    const Scene scene = loadScene(options);
    return viewer::runViewer(scene, viewerOptions);
}

// The backends a window can be: egl and each egl:DRIVER of render's names.
std::vector<std::string> eglBackendNames() {
    std::vector<std::string> names;
    for (const std::string& name : render::backendNames())
        if (render::isEgl(render::parseBackendName(name, "--backend"))) names.push_back(name);
    return names;
}

} // namespace

Command addViewCommand(CLI::App& app) {
    auto command = std::make_shared<ViewCommand>();
    CLI::App* sub = app.add_subcommand(
        "view", "open a window showing a glTF model (or the built-in sphere); keys switch modes");
    sub->add_option(
           "--mode", command->mode,
           "shading mode to start with: flat, gouraud, phong or auto (key A: per primitive the "
           "cheapest drawing within --max-error of Phong)")
        ->check(oneOf({"flat", "gouraud", "phong", "auto"}))
        ->capture_default_str();
    sub->add_option(
        "--max-error", command->maxError,
        fmt::format("auto's error budget E at the start, in 8-bit steps from Phong (keys - and +; "
                    "default {})",
                    kDefaultMaxError));
    sub->add_option(
        "--frames", command->frames,
        "draw N frames as fast as possible, print the mean and median frame time, exit");
    sub->add_option("--frame-times", command->viewerOptions.frameTimesPath,
                    "with --frames: write each frame's time in ms to FILE, one a line")
        ->type_name("FILE");
    sub->add_option("--keys", command->keys,
                    "keys to press, one before each frame, e.g. 3,S,Esc (names as listed below)");
    sub->add_option("--screenshot", command->viewerOptions.screenshotPattern,
                    "where S writes its PNG; {n} = the screenshot's number, {mode} = the mode")
        ->type_name("FILE")
        ->capture_default_str();
    sub->add_option("--panes", command->panes,
                    "start split into panes side by side, one mode each, e.g. flat,gouraud,phong "
                    "or flat,gouraud,phong,auto (key V)")
        ->type_name("MODES");
    sub->add_option("--backend", command->backend,
                    "the window's context: EGL with Mesa's default driver or the one named "
                    "(egl, egl:llvmpipe, egl:softpipe, egl:zink; default: GLX first, then EGL)")
        ->check(oneOf(eglBackendNames()));
    addRenderOptions(*sub, command->options, DrawTarget::Window);
    // --size is the window's starting size.
    sub->footer(viewer::keysHelp());
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
