#pragma once
// The render options every rendering subcommand shares (render now; compare and view later),
// parsed by CLI11 into strings and checked here, so each bad value gets one line that names
// the option.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "gpu/platform/context.h"
#include "shading/settings.h"

namespace shadelab::cli {

struct RenderOptions {
    std::string model; // empty: the built-in default scene
    std::string backend = "egl";
    std::string size = "800x600";
    std::string normals = "file";
    std::string precision = "highp";
    std::string interpolation = "perspective";
    std::optional<std::string> eye, target, up, light, ambient, diffuse, specular, background;
    double fov = 45.0;
    std::optional<double> znear, zfar;
    double shininess = 32.0;
    std::optional<int> scene, camera;
    std::optional<std::string> shaders; // --shaders DIR: edited shader files instead of the built-in
};

void addRenderOptions(CLI::App& command, RenderOptions& options);

// Throws Error naming the option for a value it cannot use. `mode` is filled in by the caller.
// Also applies --shaders, which is process-wide.
RenderSettings toSettings(const RenderOptions& options);
gpu::Backend toBackend(const RenderOptions& options);

} // namespace shadelab::cli
