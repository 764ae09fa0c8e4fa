#pragma once
// The render options every rendering subcommand shares (render now; compare and view later),
// parsed by CLI11 into strings and checked here, so each bad value gets one line that names
// the option.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <vector>

#include "cli/backends.h"
#include "scene/scene.h"
#include "shading/settings.h"

namespace shadelab::cli {

struct RenderOptions {
    std::string model; // empty: the built-in default scene
    std::optional<std::string> procedural; // --procedural SPEC (scene/procedural_scene.h)
    int samples = 4;  // --samples N: the exact backend's N x N samples per pixel
    std::string backend = "egl";
    std::string referencePrecision = "double";
    std::string size = "800x600";
    std::string normals = "file";
    std::string precision = "highp";
    std::string interpolation = "perspective";
    std::string depth = "24";   // --depth 24|float
    bool specularGuard = false; // --specular-guard
    std::optional<std::string> eye, target, up, light, ambient, diffuse, specular, background;
    double fov = 45.0;
    std::optional<double> znear, zfar;
    double shininess = 32.0;
    std::optional<int> scene, camera;
    std::optional<std::string> shaders; // --shaders DIR: edited shader files instead of the built-in
};

// `backendHelp` says what --backend means for this command.
void addRenderOptions(CLI::App& command, RenderOptions& options,
                      const std::string& backendHelp = "egl (surfaceless), osmesa, cpu (the "
                                                       "reference pipeline), or exact (ray-cast "
                                                       "ground truth of --procedural scenes)");
// --mode for commands that render one or all modes.
void addModeOption(CLI::App& command, std::string& mode);
std::vector<ShadingMode> parseModes(const std::string& mode); // "flat" ... or "all"

// Throws Error naming the option for a value it cannot use. `mode` is filled in by the caller.
// Also applies --shaders, which is process-wide.
RenderSettings toSettings(const RenderOptions& options);
BackendKind toBackend(const RenderOptions& options);
ref::RefOptions toReferenceOptions(const RenderOptions& options);
BackendOptions toBackendOptions(const RenderOptions& options); // reference + exact options

// The scene MODEL or --procedural names (or the built-in one), its warnings printed to stderr.
Scene loadScene(const RenderOptions& options);

} // namespace shadelab::cli
