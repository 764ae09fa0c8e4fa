#include "bench/calibrate.h"

#include <chrono>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "bench/bench_matrix.h"
#include "bench/bench_run.h"
#include "choice/auto_choice.h"
#include "choice/cost_file.h"
#include "choice/draw_work.h"
#include "core/process_info.h"
#include "core/statistics.h"
#include "render/scene_renderer.h"
#include "shading/drawing_choice.h"

namespace shadelab::bench {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A scene to time and the frame it is seen in (the mode set per cell).
struct Setup {
    std::string label, study;
    Scene scene;
    Frame frame;
};

// The bench's scene at a tessellation, as the bench frames and lights it.
Setup benchSetup(const std::string& name, int tessellation, Size size, int lights) {
    BenchConfig config;
    BenchCell cell;
    cell.scene = benchScene(name);
    cell.tessellation = tessellation;
    cell.size = size;
    cell.lights = lights;
    Setup s;
    s.label =
        fmt::format("{}:{}{} {}x{}", name, tessellation,
                    lights > 1 ? fmt::format(" {} lights", lights) : "", size.width, size.height);
    s.study = "bench";
    s.scene = benchSceneAt(cell.scene, tessellation);
    s.frame = cellFrame(framingScene(cell.scene), cell, config);
    return s;
}

// An untextured square of nx x ny cells (two triangles each) facing a camera straight above
// it, filling the image's height: nx = ny makes compact triangles, ny = 1 slivers as tall as
// the image, of the same area when nx * ny is the same.
Setup gridSetup(int nx, int ny, Size size) {
    Setup s;
    s.label = fmt::format("grid {}x{} {}x{}", nx, ny, size.width, size.height);
    s.study = nx == ny ? "compact" : "sliver";
    Mesh mesh;
    mesh.name = "grid";
    for (int i = 0; i <= ny; ++i)
        for (int j = 0; j <= nx; ++j) {
            mesh.positions.emplace_back(
                2.0f * static_cast<float>(j) / static_cast<float>(nx) - 1.0f, 0.0f,
                2.0f * static_cast<float>(i) / static_cast<float>(ny) - 1.0f);
            mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
        }
    const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (nx + 1) + j); };
    for (int i = 0; i < ny; ++i)
        for (int j = 0; j < nx; ++j) {
            // Counter-clockwise seen from +Y.
            mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
            mesh.indices.insert(mesh.indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    s.scene.meshes.push_back(std::move(mesh));
    s.scene.instances.push_back({});
    RenderSettings settings;
    settings.width = size.width;
    settings.height = size.height;
    settings.eye = dvec3(0.0, 1.0 / std::tan(glm::radians(22.5)), 0.0);
    settings.target = dvec3(0.0);
    settings.up = dvec3(0.0, 0.0, -1.0);
    settings.background = vec4(0.0f);
    s.frame = resolveFrame(s.scene, settings);
    return s;
}

// `count` small coarse spheres in a row: what a draw call costs.
Setup drawsSetup(int count, Size size) {
    BenchCell cell;
    cell.scene = benchScene("sphere");
    Setup s;
    s.label = fmt::format("{} draws of sphere:8 {}x{}", count, size.width, size.height);
    s.study = "draws";
    s.scene = benchSceneAt(cell.scene, 8);
    s.scene.instances.clear();
    for (int i = 0; i < count; ++i) {
        Instance instance;
        instance.worldFromModel = glm::translate(
            dmat4(1.0), dvec3(2.2 * (i % 16) - 16.5, 2.2 * (i / 16) - 2.2 * (count / 32), 0.0));
        s.scene.instances.push_back(instance);
    }
    RenderSettings settings;
    settings.width = size.width;
    settings.height = size.height;
    settings.background = vec4(0.0f);
    s.frame = resolveFrame(s.scene, settings);
    return s;
}

// What `--mode auto` draws for the bench's scene at E = 2, chosen with the shipped model: cut
// meshes (Phong's normals at new vertices, slivers along whole contours) and mixed drawings of
// two draws, so the fit sees the drawings it is asked to price. Only the modes the choice sets
// are drawn; the cell's mode stands for the frame's mode, which the choice overrides.
Setup autoSetup(const std::string& name, int tessellation, Size size) {
    Setup s = benchSetup(name, tessellation, size, 1);
    const choice::AutoDecision decision = choice::predictDrawings(
        s.scene, s.frame, 2, choice::costModelShipped(render::toString(render::BackendKind::Egl)));
    s.label = fmt::format("auto {}:{} {}x{} ({})", name, tessellation, size.width, size.height,
                          decision.mix());
    s.study = "auto";
    s.scene = withChoices(s.scene, s.frame, decision.choices());
    return s;
}

std::vector<Setup> setups(bool small) {
    std::vector<Setup> out;
    const Size qvga{400, 300}, svga{800, 600}, hd{1920, 1080}, vga{640, 480};
    if (small) {
        out.push_back(benchSetup("sphere", 16, qvga, 1));
        out.push_back(gridSetup(16, 16, qvga));
        out.push_back(gridSetup(256, 1, qvga));
        return out;
    }
    for (int t : {8, 32, 128, 512}) {
        out.push_back(benchSetup("sphere", t, qvga, 1));
        out.push_back(benchSetup("sphere", t, hd, 1));
    }
    out.push_back(benchSetup("sphere", 32, svga, 1));
    out.push_back(
        benchSetup("sphere", 1024, svga, 1)); // a million triangles: where vertices decide
    for (int t : {16, 64, 256}) {
        out.push_back(benchSetup("torus", t, svga, 1));
        out.push_back(benchSetup("torus", t, hd, 1));
    }
    for (int t : {2, 8, 32}) {
        out.push_back(benchSetup("teapot", t, svga, 1));
        out.push_back(benchSetup("teapot", t, hd, 1));
    }
    out.push_back(benchSetup("plane", 4, svga, 1));
    out.push_back(benchSetup("plane", 64, svga, 1));
    out.push_back(benchSetup("facet", 4, svga, 1));
    out.push_back(benchSetup("lights", 64, svga, 2));
    out.push_back(benchSetup("lights", 64, svga, 8));
    out.push_back(benchSetup("lights", 8, hd, 4));
    // Slivers against compact triangles of the same area and count: strips a quarter, one and
    // four pixels wide at 1920x1080 (four times that at 640x480) against square grids.
    for (Size size : {vga, hd}) {
        out.push_back(gridSetup(8, 8, size));
        for (const auto& [strips, side] :
             {std::pair{4096, 64}, std::pair{1024, 32}, std::pair{256, 16}}) {
            out.push_back(gridSetup(side, side, size));
            out.push_back(gridSetup(strips, 1, size));
        }
    }
    out.push_back(gridSetup(256, 256, hd));
    out.push_back(drawsSetup(64, svga));
    for (const auto& [name, t] :
         {std::pair{"sphere", 16}, std::pair{"torus", 32}, std::pair{"teapot", 8}}) {
        out.push_back(autoSetup(name, t, hd));
        out.push_back(autoSetup(name, t, svga));
    }
    return out;
}

using Say = std::function<void(const std::string&)>;

// A (scene, mode) with a renderer of its own, alive for the rounds.
struct TimedCell {
    const Setup* setup;
    Frame frame;
    std::unique_ptr<render::SceneRenderer> renderer;
    std::vector<double> roundMediansMs;
};

// Every scene's cells on `backend`, each drawn once: compiled and uploaded, untimed.
std::vector<TimedCell> warmCells(const std::vector<Setup>& scenes, render::BackendKind backend,
                                 render::GpuContexts& contexts, const Say& say) {
    std::vector<TimedCell> timed;
    for (const Setup& s : scenes)
        for (ShadingMode mode : kAllShadingModes) {
            if (s.study == "auto" && mode != ShadingMode::Phong)
                continue; // its modes are the choice's
            TimedCell t{&s, s.frame, nullptr, {}};
            t.frame.mode = mode;
            say(fmt::format("{}: {} {} (compiling, uploading)", render::toString(backend), s.label,
                            toString(mode)));
            t.renderer = render::makeSceneRenderer(backend, s.scene, {}, &contexts);
            t.renderer->render(t.frame); // compiles and uploads, untimed
            timed.push_back(std::move(t));
        }
    return timed;
}

// One round of one cell: frames drawn until there are enough and enough time has passed; their
// median.
double timeRound(TimedCell& t, const CalibrationOptions& options) {
    t.renderer->makeCurrent();
    t.renderer->draw(t.frame); // this cell's framebuffer, warm
    const auto start = Clock::now();
    std::vector<double> framesMs;
    while (static_cast<int>(framesMs.size()) < options.minimumFrames ||
           millisecondsSince(start) < options.msPerCell) {
        const auto frame = Clock::now();
        t.renderer->draw(t.frame);
        framesMs.push_back(millisecondsSince(frame));
    }
    return median(framesMs);
}

// The cells measured, the model fitted to them, and each cell's fitted time and the fit's
// quality.
void fitCells(const std::vector<TimedCell>& timed, BackendCalibration& calibration) {
    std::vector<FitSample> samples;
    for (const TimedCell& t : timed) {
        CalibrationCell cell;
        cell.label = t.setup->study == "auto"
                         ? t.setup->label
                         : fmt::format("{} {}", t.setup->label, toString(t.frame.mode));
        cell.study = t.setup->study;
        cell.mode = t.frame.mode;
        cell.counts = choice::termCounts(choice::frameWork(t.setup->scene, t.frame));
        // The median of the rounds' medians: a round the machine slowed down for does not
        // count.
        cell.measuredMs = median(t.roundMediansMs);
        samples.push_back({cell.counts, cell.measuredMs});
        calibration.cells.push_back(std::move(cell));
    }
    calibration.model = fitCostTerms(samples);
    std::vector<double> fitted, measured;
    for (CalibrationCell& cell : calibration.cells) {
        cell.fittedMs = calibration.model.of(cell.counts);
        fitted.push_back(cell.fittedMs);
        measured.push_back(cell.measuredMs);
    }
    calibration.quality = fitQuality(fitted, measured);
}

BackendCalibration calibrateBackend(render::BackendKind backend, const std::vector<Setup>& scenes,
                                    const CalibrationOptions& options, const Say& say) {
    const auto began = Clock::now();
    BackendCalibration calibration;
    calibration.backend = backend;
    calibration.machine = machineDescription();
    calibration.threads = choice::rasteriserThreads(render::toString(backend));
    render::GpuContexts contexts;
    if (render::isGpu(backend))
        calibration.driver = contexts.get(backend).description();
    else
        calibration.driver = choice::cpuDriverDescription();
    std::vector<TimedCell> timed = warmCells(scenes, backend, contexts, say);
    for (int round = 0; round < options.rounds; ++round)
        for (TimedCell& t : timed) {
            say(fmt::format("{}: {} {} (round {}/{})", render::toString(backend), t.setup->label,
                            toString(t.frame.mode), round + 1, options.rounds));
            t.roundMediansMs.push_back(timeRound(t, options));
        }
    fitCells(timed, calibration);
    calibration.seconds = millisecondsSince(began) / 1000.0;
    return calibration;
}

} // namespace

std::vector<BackendCalibration> calibrate(const CalibrationOptions& options) {
    const std::vector<Setup> scenes = setups(options.small);
    // Progress: per backend, each cell compiled once and timed once a round.
    std::size_t cellsPerBackend = 0;
    for (const Setup& s : scenes)
        cellsPerBackend += s.study == "auto" ? 1 : 3;
    const int perBackend = static_cast<int>(cellsPerBackend) * (1 + options.rounds);
    const int total = perBackend * static_cast<int>(options.backends.size());
    int done = 0;
    const Say say = [&](const std::string& text) {
        if (options.progress) options.progress(done, total, text);
        ++done;
    };
    std::vector<BackendCalibration> out;
    for (render::BackendKind backend : options.backends)
        out.push_back(calibrateBackend(backend, scenes, options, say));
    return out;
}

} // namespace shadelab::bench
