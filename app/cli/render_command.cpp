// shadelab render: draw a scene with one or all three shading modes, write PNGs.
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "cli/render_options.h"
#include "core/error.h"
#include "core/atomic_write.h"
#include "core/image_io.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

struct RenderCommand {
    RenderOptions options;
    std::string output;
    std::string mode = "phong";

    int run() const;
};

// --mode all writes OUT-flat.png, OUT-gouraud.png and OUT-phong.png beside OUT.png.
fs::path outputFor(const fs::path& output, ShadingMode mode, bool all) {
    if (!all) return output;
    fs::path named = output;
    named.replace_filename(output.stem().string() + "-" + toString(mode) + output.extension().string());
    return named;
}

int RenderCommand::run() const {
    RenderSettings settings = toSettings(options);
    const fs::path outputPath(output);
    if (outputPath.extension() != ".png" && outputPath.extension() != ".PNG")
        throw Error("-o {}: the output must be a .png file", output);
    const BackendOptions backendOptions = toBackendOptions(options, {toBackend(options)});
    const Scene scene = loadScene(options);
    auto renderer = render::makeSceneRenderer(toBackend(options), scene, backendOptions);

    // Every image is rendered before any is written: a failure leaves no partial set behind.
    std::vector<std::pair<fs::path, Image>> images;
    for (ShadingMode m : parseModes(mode)) {
        settings.mode = m;
        images.emplace_back(outputFor(outputPath, m, mode == "all"),
                            renderer->render(resolveFrame(scene, settings)));
    }
    // All land or none do: every file is complete on disk before the first replaces its target.
    FileSet files;
    for (const auto& [path, image] : images) files.stage(path, encodePng(image, path.string()));
    files.commit();
    for (const auto& [path, image] : images) std::cout << "wrote " << path.string() << '\n';
    return kExitOk;
}

} // namespace

Command addRenderCommand(CLI::App& app) {
    auto command = std::make_shared<RenderCommand>();
    CLI::App* sub = app.add_subcommand("render", "render a glTF model (or the built-in sphere) to PNG");
    sub->add_option("-o,--output", command->output, "output PNG; with --mode all, OUT-MODE.png each")
        ->required();
    addModeOption(*sub, command->mode);
    addRenderOptions(*sub, command->options, DrawTarget::Headless);
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
