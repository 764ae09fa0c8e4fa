#include "bench/bench_run.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "render/scene_renderer.h"
#include "scene/procedural_scene.h"
#include "shading/frame.h"

namespace shadelab::bench {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Timing summarise(std::vector<std::vector<double>> rounds) {
    Timing timing;
    for (const std::vector<double>& round : rounds) {
        timing.framesMs.insert(timing.framesMs.end(), round.begin(), round.end());
        timing.roundMediansMs.push_back(quantile(round, 0.5));
    }
    timing.medianMs = quantile(timing.framesMs, 0.5);
    timing.q1Ms = quantile(timing.framesMs, 0.25);
    timing.q3Ms = quantile(timing.framesMs, 0.75);
    timing.minMs = quantile(timing.framesMs, 0.0);
    timing.maxMs = quantile(timing.framesMs, 1.0);
    return timing;
}

// The cells of one scene at one tessellation share the uploaded scene; their rounds
// interleave, so a change in the machine's load falls on all of them alike. Every backend is
// driven through render::SceneRenderer, as `render` and `compare` draw: draw() is the timed
// frame, readBack() is timed apart.
class GroupRunner {
public:
    GroupRunner(const BenchConfig& config, const std::vector<BenchCell>& cells,
                const std::vector<std::size_t>& group, const Scene& framing, BenchResults& results,
                render::GpuContexts& contexts, const std::function<void(const std::string&)>& step)
        : config_(config), cells_(cells), group_(group), framing_(framing), results_(results),
          contexts_(contexts), step_(step) {}

    void run() {
        const BenchCell& first = cells_[group_.front()];
        const Scene scene = benchSceneAt(first.scene, first.tessellation);
        // One warm renderer per backend (a GPU one draws every precision: the shader variant
        // follows the frame) and, on the cpu backend, per precision (double or half).
        std::map<RendererKey, std::unique_ptr<render::SceneRenderer>> renderers;
        for (std::size_t index : group_) {
            const BenchCell& cell = cells_[index];
            if (renderers.count(keyOf(cell))) continue;
            if (render::isGpu(cell.backend))
                results_.backendDescriptions[render::toString(cell.backend)] = contexts_.get(cell.backend).description();
            renderers[keyOf(cell)] = render::makeSceneRenderer(cell.backend, scene, optionsOf(cell), &contexts_);
        }

        std::vector<std::vector<std::vector<double>>> rounds(group_.size());
        std::vector<double> firstFrameMs(group_.size()), readbackMs(group_.size());
        std::vector<Image> images(group_.size());

        // First frames: a fresh renderer (GPU: compiles its program, uploads the mesh).
        for (std::size_t g = 0; g < group_.size(); ++g) {
            const BenchCell& cell = cells_[group_[g]];
            const Frame frame = cellFrame(framing_, cell, config_);
            const auto start = Clock::now();
            {
                const auto fresh = render::makeSceneRenderer(cell.backend, scene, optionsOf(cell), &contexts_);
                images[g] = fresh->render(frame);
            }
            firstFrameMs[g] = millisecondsSince(start);
            if (render::isGpu(cell.backend)) {
                render::SceneRenderer& renderer = *renderers[keyOf(cell)];
                renderer.makeCurrent();
                for (int i = 0; i < config_.warmup; ++i) renderer.draw(frame);
            }
        }

        // Each round starts at another cell (spread evenly over the group), so an effect of the
        // order within a round falls on different cells. (It did not remove the slow first cell
        // after a backend switch; the warm-up below did.)
        const std::size_t groupSize = group_.size();
        for (int round = 0; round < config_.repeats; ++round)
            for (std::size_t step = 0; step < groupSize; ++step) {
                const std::size_t g =
                    (step + static_cast<std::size_t>(round) * groupSize / static_cast<std::size_t>(config_.repeats)) %
                    groupSize;
                const BenchCell& cell = cells_[group_[g]];
                step_(fmt::format("{} (round {}/{})", cell.label(), round + 1, config_.repeats));
                const Frame frame = cellFrame(framing_, cell, config_);
                std::vector<double>& times = rounds[g].emplace_back();
                render::SceneRenderer& renderer = *renderers[keyOf(cell)];
                if (render::isGpu(cell.backend)) {
                    renderer.makeCurrent(); // egl and osmesa alternate
                    // Untimed: one frame for another cell's framebuffer size; after another
                    // backend's cells (a cpu cell leaves llvmpipe idle for up to seconds) frames
                    // for a while: the first egl cell after the cpu ones measured a Phong
                    // sphere at 4.3 ms against osmesa's 2.5 ms in every round, and 2.9 against
                    // 2.9 after 200 ms of frames (3 frames were not enough).
                    const bool switched = previousBackend_ != cell.backend;
                    const auto warm = Clock::now();
                    do renderer.draw(frame);
                    while (switched && millisecondsSince(warm) < config_.switchWarmupMs);
                    for (int i = 0; i < config_.frames; ++i) {
                        const auto start = Clock::now();
                        renderer.draw(frame);
                        times.push_back(millisecondsSince(start));
                    }
                    if (round + 1 == config_.repeats) {
                        std::vector<double> readbacks;
                        for (int i = 0; i < 3; ++i) {
                            const auto start = Clock::now();
                            images[g] = renderer.readBack(frame);
                            readbacks.push_back(millisecondsSince(start));
                        }
                        readbackMs[g] = quantile(readbacks, 0.5);
                    }
                } else {
                    for (int i = 0; i < config_.cpuFrames; ++i) {
                        const auto start = Clock::now();
                        renderer.draw(frame);
                        times.push_back(millisecondsSince(start));
                    }
                    images[g] = renderer.readBack(frame);
                }
                previousBackend_ = cell.backend;
            }

        for (std::size_t g = 0; g < group_.size(); ++g) {
            BenchRow row;
            row.cell = cells_[group_[g]];
            row.triangles = scene.triangleCount();
            row.timing = summarise(std::move(rounds[g]));
            row.timing.firstFrameMs = firstFrameMs[g];
            row.timing.readbackMedianMs = readbackMs[g];
            for (int y = 0; y < images[g].height(); ++y)
                for (int x = 0; x < images[g].width(); ++x)
                    if (images[g].at(x, y).a > 0) ++row.coveredPixels;
            const ExactImage* exact = results_.exactFor(row.cell);
            row.accuracy = measureAccuracy(images[g], exact->result);
            if (keepsImage(config_, row.cell)) results_.images[results_.rows.size()] = std::move(images[g]);
            results_.rows.push_back(std::move(row));
        }
    }

private:
    using RendererKey = std::pair<render::BackendKind, ref::RefPrecision>;
    static RendererKey keyOf(const BenchCell& cell) {
        return {cell.backend, render::isGpu(cell.backend) ? ref::RefPrecision::Double : optionsOf(cell).reference.precision};
    }
    static render::BackendOptions optionsOf(const BenchCell& cell) {
        // cpu: highp is the double reference (what `--backend cpu` draws), mediump the IEEE
        // half emulation of the fragment shader.
        render::BackendOptions options;
        options.reference.precision = cell.precision == Precision::Mediump ? ref::RefPrecision::Half
                                                                           : ref::RefPrecision::Double;
        return options;
    }

    const BenchConfig& config_;
    const std::vector<BenchCell>& cells_;
    const std::vector<std::size_t>& group_;
    const Scene& framing_;
    BenchResults& results_;
    render::GpuContexts& contexts_;
    const std::function<void(const std::string&)>& step_;
    std::optional<render::BackendKind> previousBackend_; // of the cell measured last
};

} // namespace

std::string machineDescription() {
    std::ifstream in("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    return fmt::format("{} ({} hardware threads)", model, std::thread::hardware_concurrency());
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const double position = q * static_cast<double>(values.size() - 1);
    const auto below = static_cast<std::size_t>(position);
    const std::size_t above = std::min(below + 1, values.size() - 1);
    const double fraction = position - static_cast<double>(below);
    return values[below] + (values[above] - values[below]) * fraction;
}

double BenchRow::trianglesPerSecond() const {
    return timing.medianMs > 0.0 ? static_cast<double>(triangles) / (timing.medianMs * 1e-3) : 0.0;
}

double BenchRow::fragmentsPerSecond() const {
    return timing.medianMs > 0.0 ? static_cast<double>(coveredPixels) / (timing.medianMs * 1e-3) : 0.0;
}

const ExactImage* BenchResults::exactFor(const BenchCell& cell) const {
    for (const ExactImage& exact : exactImages)
        if (exact.scene == cell.scene.name && exact.size.width == cell.size.width &&
            exact.size.height == cell.size.height && exact.lights == cell.lights)
            return &exact;
    return nullptr;
}

render::BackendKind shownBackend(const BenchConfig& config) {
    for (render::BackendKind backend : config.backends)
        if (render::isGpu(backend)) return backend;
    return config.backends.empty() ? render::BackendKind::Cpu : config.backends.front();
}

Precision shownPrecision(const BenchConfig& config) {
    const bool highp = std::find(config.precisions.begin(), config.precisions.end(),
                                 Precision::Highp) != config.precisions.end();
    return highp || config.precisions.empty() ? Precision::Highp : config.precisions.front();
}

Size referenceSize(const BenchConfig& config) {
    return config.sizes.empty() ? Size{} : config.sizes[config.sizes.size() / 2];
}

bool isShown(const BenchConfig& config, const BenchCell& cell) {
    const Size size = referenceSize(config);
    return cell.backend == shownBackend(config) && cell.precision == shownPrecision(config) &&
           cell.size.width == size.width && cell.size.height == size.height;
}

int shownLightCount(const BenchScene& scene) {
    return scene.lightCounts.empty() ? 1 : scene.lightCounts.front(); // ascending
}

bool keepsImage(const BenchConfig& config, const BenchCell& cell) {
    return !config.scenes.empty() && cell.scene.name == config.scenes.front().name &&
           isShown(config, cell) && cell.interpolation == Interpolation::Perspective &&
           cell.lights == shownLightCount(cell.scene);
}

BenchResults runBench(const BenchConfig& config, const ProgressCallback& progress) {
    // Mesa's on-disk shader cache would turn a first frame's compilation into a file read on
    // every run after the first; the first-frame time is meant to include compiling.
    ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    const auto start = Clock::now();
    BenchResults results;
    results.config = config;
    const std::vector<BenchCell> cells = expandMatrix(config);

    int exactCount = 0;
    for (const BenchScene& scene : config.scenes)
        exactCount += static_cast<int>(sizesOf(scene, config).size() * scene.lightCounts.size());
    const int total = exactCount + static_cast<int>(cells.size()) * config.repeats;
    int done = 0;
    const std::function<void(const std::string&)> step = [&](const std::string& label) {
        if (progress) progress(done, total, label);
        ++done;
    };

    render::GpuContexts contexts;
    for (const BenchScene& scene : config.scenes) {
        const Scene framing = framingScene(scene);
        for (const Size& size : sizesOf(scene, config))
            for (int lights : scene.lightCounts) {
                BenchCell cell{scene, ShadingMode::Phong, 0, render::BackendKind::Exact, Precision::Highp,
                               Interpolation::Perspective, size, lights};
                step(fmt::format("exact {} {}x{}{}", scene.name, size.width, size.height,
                                 lights != 1 ? fmt::format(" {} lights", lights) : ""));
                const auto exactStart = Clock::now();
                exact::ExactOptions options;
                options.samplesPerAxis = config.exactSamples;
                ExactImage exact{scene.name, size, lights,
                                 exact::renderExactDetailed(framing, cellFrame(framing, cell, config), options)};
                exact.renderSeconds = millisecondsSince(exactStart) * 1e-3;
                results.exactImages.push_back(std::move(exact));
            }
        for (int tessellation : scene.tessellations) {
            std::vector<std::size_t> group;
            for (std::size_t i = 0; i < cells.size(); ++i)
                if (cells[i].scene.name == scene.name && cells[i].tessellation == tessellation)
                    group.push_back(i);
            if (group.empty()) continue;
            GroupRunner(config, cells, group, framing, results, contexts, step).run();
        }
    }
    results.backendDescriptions["cpu"] = "shadelab's reference pipeline (double; mediump: IEEE half emulation)";
    results.machine = machineDescription();
    results.totalSeconds = millisecondsSince(start) * 1e-3;
    if (progress) progress(total, total, "done");
    return results;
}

} // namespace shadelab::bench
