#pragma once
// `shadelab view`: a window that draws a Scene with the same gpu::Renderer and shaders as
// `render`, into its default framebuffer, with keys to switch what the lecture compares
// (viewer/keys.h) and a mouse-driven orbit camera (viewer/orbit_camera.h).
#include <optional>
#include <string>
#include <vector>

#include "gpu/platform/context.h"
#include "scene/scene.h"
#include "shading/settings.h"
#include "viewer/keys.h"

namespace shadelab::viewer {

struct ViewerOptions {
    RenderSettings settings; // the start: mode, camera, light, window size (--size)
    bool startInAuto =
        false;      // --mode auto (settings.mode is then Phong, drawn until the first choice)
    int budget = 2; // --max-error: auto's budget E at the start (A, - and +)
    std::optional<int> frames; // --frames N: draw N frames, print frame times, exit
    std::optional<std::string>
        frameTimesPath; // --frame-times FILE: with --frames, each frame's ms, one a line
    std::vector<Action> scriptedKeys; // --keys: one applied before each frame, in order
    // Where S writes: {n} becomes the screenshot's number in this run (1, 2, ...), {mode} the
    // shading mode.
    std::string screenshotPattern = "shadelab-view-{n}-{mode}.png";
    // --backend egl[:DRIVER]: the window's context is EGL's with that Mesa driver (none: GLX
    // first, as glmark2 does). auto weighs its drawings with that backend's cost model, so
    // `view --mode auto` chooses what `render --mode auto` on it chooses for the same camera.
    std::optional<gpu::GlDriver> eglDriver;
    std::string costModel = "egl";
    // --panes MODES: start split into these panes (V toggles them; empty: flat, Gouraud, Phong
    // when V is pressed). An auto pane is `autoPanes`' true at its place, its mode Phong (what
    // auto is asked about).
    std::vector<ShadingMode> panes;
    std::vector<bool> autoPanes;
    // The scene's --procedural spec, which < and > tessellate again ("": a file or the built-in
    // scene, which they leave as it is).
    std::string procedural;
};

// Opens the window and runs until Esc / Q, the window is closed, or --frames are drawn.
// Returns the exit code (0). Throws Error if no window can open.
int runViewer(const Scene& scene, const ViewerOptions& options);

} // namespace shadelab::viewer
