#pragma once
// The render options every rendering subcommand shares (render now; compare and view later),
// parsed by CLI11 into strings and checked here, so each bad value gets one line that names
// the option.
#include <optional>
#include <string>

#include <vector>

#include <CLI/CLI.hpp>

#include "render/scene_renderer.h"
#include "scene/scene.h"
#include "shading/settings.h"

namespace shadelab::cli {

using render::BackendKind;
using render::BackendOptions;

struct RenderOptions {
    std::string model;                     // empty: the built-in default scene
    std::optional<std::string> procedural; // --procedural SPEC (scene/procedural_scene.h)
    std::optional<int> samples; // --samples N: the exact backend's N x N samples per pixel (4)
    std::string backend = "egl";
    std::optional<std::string> referencePrecision; // the cpu backend's arithmetic (double)
    std::string size = "800x600";
    std::string normals = "file";
    std::string precision = "highp";
    std::string interpolation = "perspective";
    std::string depth = "24";                            // --depth 24|float
    bool specularGuard = false;                          // --specular-guard
    bool renormalize = false;                            // --renormalize
    std::string lightTerms = "ambient,diffuse,specular"; // --light-terms
    std::optional<std::string> eye, target, viewDirection, up, light, ambient, diffuse, specular,
        background;
    double fov = 45.0;
    std::optional<double> znear, zfar;
    double shininess = 32.0;
    int lights = 1; // --lights N
    std::optional<int> scene, camera;
    std::optional<std::string>
        shaders; // --shaders DIR: edited shader files instead of the built-in
};

// Which renderers a command draws with: a headless one it picks with --backend (render,
// compare: --backend, --samples, --reference-precision and --depth exist), or the window's own
// GLES context (view: they do not, so its help does not list them).
enum class DrawTarget { Headless, Window };
// `backendHelp` says what --backend means for this command (Headless only).
void addRenderOptions(CLI::App& command, RenderOptions& options, DrawTarget target,
                      const std::string& backendHelp = "egl (surfaceless), osmesa, cpu (the "
                                                       "reference pipeline), or exact (ray-cast "
                                                       "ground truth of --procedural scenes)");
// --mode for commands that render one or all modes.
void addModeOption(CLI::App& command, std::string& mode);
std::vector<ShadingMode> parseModes(const std::string& mode); // "flat" ... or "all" (not "auto")

// Throws Error naming the option for a value it cannot use. `mode` is filled in by the caller.
// Also applies --shaders, which is process-wide.
RenderSettings toSettings(const RenderOptions& options);
BackendKind toBackend(const RenderOptions& options);
ref::RefOptions toReferenceOptions(const RenderOptions& options);
// The reference's and the exact backend's options. `drawnBy` are the backends the command draws
// with: an option none of them uses is refused (--samples without exact, --reference-precision
// without cpu) rather than ignored.
BackendOptions toBackendOptions(const RenderOptions& options,
                                const std::vector<BackendKind>& drawnBy);

// The scene MODEL or --procedural names (or the built-in one), its warnings printed to stderr.
Scene loadScene(const RenderOptions& options);

} // namespace shadelab::cli
