// shadelab view: the interactive window (app/viewer/), with the render options of `render`.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/render_options.h"
#include "core/error.h"
#include "scene/procedural.h"
#include "viewer/keys.h"
#include "viewer/viewer.h"

namespace shadelab::cli {
namespace {

struct ViewCommand {
    RenderOptions options;
    std::string mode = "phong";
    std::optional<int> frames;
    std::optional<std::string> keys;
    std::optional<std::string> procedural;
    viewer::ViewerOptions viewerOptions;

    int run();
};

// --procedural teapot:N or sphere:SxR: a formula mesh of any size, for measuring frame times
// on a model of a chosen triangle count (e.g. teapot:15, 14,280 triangles).
Scene proceduralScene(const std::string& spec) {
    const auto fail = [&]() -> Error {
        return Error("--procedural '{}': expected teapot:N (N >= 2) or sphere:SxR (S >= 3, R >= 2)",
                     spec);
    };
    Scene scene;
    Material material;
    material.baseColorFactor = vec4(0.85f, 0.85f, 0.8f, 1.0f);
    scene.materials.push_back(material);
    int first = 0, second = 0;
    char separator = 0;
    if (spec.rfind("teapot:", 0) == 0) {
        if (std::sscanf(spec.c_str() + 7, "%d%c", &first, &separator) != 1 || first < 2 || first > 200)
            throw fail();
        scene.meshes.push_back(procedural::teapot(first));
    } else if (spec.rfind("sphere:", 0) == 0) {
        if (std::sscanf(spec.c_str() + 7, "%dx%d%c", &first, &second, &separator) != 2 ||
            first < 3 || second < 2 || first > 4000 || second > 4000)
            throw fail();
        scene.meshes.push_back(procedural::uvSphere(first, second));
    } else {
        throw fail();
    }
    scene.meshes[0].material = 0;
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

int ViewCommand::run() {
    // Everything that can fail on the user's input fails here, before a window opens.
    if (options.backend != "egl")
        throw Error("--backend {}: view draws through its window's own GLES context; --backend "
                    "chooses a headless backend for render and compare",
                    options.backend);
    if (options.depth != "24")
        throw Error("--depth {}: view's window has a 24-bit depth buffer; --depth applies to "
                    "render and compare",
                    options.depth);
    if (frames && *frames <= 0) throw Error("--frames {}: must be at least 1", *frames);
    viewerOptions.settings = toSettings(options);
    viewerOptions.settings.mode = parseModes(mode).front();
    viewerOptions.frames = frames;
    if (keys) viewerOptions.scriptedKeys = viewer::parseKeyList(*keys);
    if (procedural && !options.model.empty())
        throw Error("--procedural {}: give a MODEL or --procedural, not both", *procedural);
    const Scene scene = procedural ? proceduralScene(*procedural) : loadScene(options);
    return viewer::runViewer(scene, viewerOptions);
}

} // namespace

Command addViewCommand(CLI::App& app) {
    auto command = std::make_shared<ViewCommand>();
    CLI::App* sub = app.add_subcommand(
        "view", "open a window showing a glTF model (or the built-in sphere); keys switch modes");
    sub->add_option("--mode", command->mode, "shading mode to start with: flat, gouraud or phong")
        ->check(CLI::IsMember({"flat", "gouraud", "phong"}))
        ->capture_default_str();
    sub->add_option("--frames", command->frames,
                    "draw N frames as fast as possible, print the mean and median frame time, exit");
    sub->add_option("--keys", command->keys,
                    "keys to press, one before each frame, e.g. 3,S,Esc (names as listed below)");
    sub->add_option("--screenshot", command->viewerOptions.screenshotPattern,
                    "where S writes its PNG; {n} = the screenshot's number, {mode} = the mode")
        ->capture_default_str();
    sub->add_option("--procedural", command->procedural,
                    "instead of MODEL: teapot:N (64 N^2 - 8 N triangles) or sphere:SxR "
                    "(2 S (R - 1) triangles), for measuring speed");
    addRenderOptions(*sub, command->options,
                     "not used by view (it draws through its window's GLES context); only the "
                     "default is accepted");
    // --size is the window's starting size.
    sub->footer(viewer::keysHelp());
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
