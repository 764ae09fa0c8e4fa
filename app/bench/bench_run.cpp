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

#include "bench/exact_file.h"
#include "choice/auto_choice.h"
#include "choice/cost_file.h"
#include "choice/draw_work.h"
#include "core/atomic_write.h"
#include "core/build_info.h"
#include "core/process_info.h"
#include "render/draw_scene.h"
#include "render/scene_renderer.h"
#include "scene/procedural_scene.h"
#include "shading/drawing_choice.h"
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
        timing.roundMediansMs.push_back(median(round));
    }
    timing.frames = timing.framesMs.size();
    timing.medianMs = median(timing.framesMs);
    timing.q1Ms = quantile(timing.framesMs, 0.25);
    timing.q3Ms = quantile(timing.framesMs, 0.75);
    timing.minMs = quantile(timing.framesMs, 0.0);
    timing.maxMs = quantile(timing.framesMs, 1.0);
    return timing;
}

std::size_t coveredPixels(const Image& image) {
    std::size_t covered = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (image.at(x, y).a > 0) ++covered;
    return covered;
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
          contexts_(contexts), step_(step),
          scene_(benchSceneAt(cells[group.front()].scene, cells[group.front()].tessellation)),
          rounds_(group.size()), oracleRounds_(group.size()), firstFrameMs_(group.size()),
          readbackMs_(group.size()), images_(group.size()) {}

    void run() {
        makeRenderers();
        decideAutoCells();
        drawFirstFrames();
        timeRounds();
        for (std::size_t g = 0; g < group_.size(); ++g)
            recordRow(g);
    }

private:
    // One warm renderer per backend (a GPU one draws every precision: the shader variant
    // follows the frame) and, on the cpu backend, per precision (double or half).
    void makeRenderers() {
        for (std::size_t index : group_) {
            const BenchCell& cell = cells_[index];
            if (renderers_.count(keyOf(cell))) continue;
            if (render::isGpu(cell.backend))
                results_.provenance.drivers[render::toString(cell.backend)] =
                    contexts_.get(cell.backend).description();
            renderers_[keyOf(cell)] =
                render::makeSceneRenderer(cell.backend, scene_, optionsOf(cell), &contexts_);
        }
    }

    // Auto cells: the choices, predicted and measured, each with a renderer of its own.
    void decideAutoCells() {
        for (std::size_t g = 0; g < group_.size(); ++g)
            if (const BenchCell& cell = cells_[group_[g]]; cell.isAuto()) {
                step_(fmt::format("{} (deciding)", cell.label()));
                AutoDrawings& a = autos_.emplace(g, decide(cell, scene_)).first->second;
                a.predicted = render::makeSceneRenderer(cell.backend, a.predictedScene,
                                                        optionsOf(cell), &contexts_);
                a.oracle = render::makeSceneRenderer(cell.backend, a.oracleScene, optionsOf(cell),
                                                     &contexts_);
            }
    }

    // What a cell draws: its scene and frame, and (auto) the oracle's beside it.
    std::pair<const Scene*, Frame> drawn(std::size_t g) const {
        const auto it = autos_.find(g);
        if (it != autos_.end()) return {&it->second.predictedScene, it->second.predictedFrame};
        return {&scene_, cellFrame(framing_, cells_[group_[g]], config_)};
    }

    render::SceneRenderer& rendererOf(std::size_t g) {
        const auto it = autos_.find(g);
        return it != autos_.end() ? *it->second.predicted : *renderers_[keyOf(cells_[group_[g]])];
    }

    // First frames: a fresh renderer (GPU: compiles its program, uploads the mesh).
    void drawFirstFrames() {
        for (std::size_t g = 0; g < group_.size(); ++g) {
            const BenchCell& cell = cells_[group_[g]];
            const auto [cellScene, frame] = drawn(g);
            const auto start = Clock::now();
            {
                const auto fresh = render::makeSceneRenderer(cell.backend, *cellScene,
                                                             optionsOf(cell), &contexts_);
                images_[g] = fresh->render(frame);
            }
            firstFrameMs_[g] = millisecondsSince(start);
            if (render::isGpu(cell.backend)) warmUp(g, frame);
        }
    }

    // The warm renderer's untimed frames before the rounds (an auto cell's oracle's too).
    void warmUp(std::size_t g, const Frame& frame) {
        render::SceneRenderer& renderer = rendererOf(g);
        renderer.makeCurrent();
        for (int i = 0; i < config_.warmup; ++i)
            renderer.draw(frame);
        if (autos_.count(g)) {
            AutoDrawings& a = autos_.at(g);
            a.oracle->makeCurrent();
            for (int i = 0; i < config_.warmup; ++i)
                a.oracle->draw(a.oracleFrame);
        }
    }

    void timeRounds() {
        for (int round = 0; round < config_.repeats; ++round)
            for (std::size_t step = 0; step < group_.size(); ++step)
                timeCell(cellAt(round, step), round);
    }

    // Each round starts at another cell (spread evenly over the group), so an effect of the
    // order within a round falls on different cells. (It did not remove the slow first cell
    // after a backend switch; the warm-up in timeFrames did.)
    std::size_t cellAt(int round, std::size_t step) const {
        const std::size_t groupSize = group_.size();
        return (step + static_cast<std::size_t>(round) * groupSize /
                           static_cast<std::size_t>(config_.repeats)) %
               groupSize;
    }

    // One cell's turn in a round: its frames, its image after the last round, and (auto) the
    // oracle's frames.
    void timeCell(std::size_t g, int round) {
        const BenchCell& cell = cells_[group_[g]];
        step_(fmt::format("{} (round {}/{})", cell.label(), round + 1, config_.repeats));
        const Frame frame = drawn(g).second;
        render::SceneRenderer& renderer = rendererOf(g);
        timeFrames(cell, renderer, frame, rounds_[g].emplace_back());
        if (round + 1 == config_.repeats) readBack(g, cell, renderer, frame);
        // The oracle's choice right after, so both see the same load.
        if (autos_.count(g)) {
            AutoDrawings& a = autos_.at(g);
            timeFrames(cell, *a.oracle, a.oracleFrame, oracleRounds_[g].emplace_back());
        }
    }

    // The cell's image; on a GPU timed, the median of three readbacks.
    void readBack(std::size_t g, const BenchCell& cell, render::SceneRenderer& renderer,
                  const Frame& frame) {
        if (render::isGpu(cell.backend)) {
            std::vector<double> readbacks;
            for (int i = 0; i < 3; ++i) {
                const auto start = Clock::now();
                images_[g] = renderer.readBack(frame);
                readbacks.push_back(millisecondsSince(start));
            }
            readbackMs_[g] = median(readbacks);
        } else {
            images_[g] = renderer.readBack(frame);
        }
    }

    // The cell's row in the results, and its image where the contact sheet shows it.
    void recordRow(std::size_t g) {
        BenchRow row = rowOf(g);
        if (keepsImage(config_, row.cell))
            results_.images[results_.rows.size()] = std::move(images_[g]);
        results_.rows.push_back(std::move(row));
    }

    // What the cell drew, its times, and its image against the exact one.
    BenchRow rowOf(std::size_t g) {
        BenchRow row;
        row.cell = cells_[group_[g]];
        row.triangles = drawn(g).first->triangleCount();
        {
            const auto [cellScene, frame] = drawn(g);
            row.predictedMs =
                costModel(row.cell.backend).frameMs(choice::frameWork(*cellScene, frame));
        }
        row.timing = summarise(std::move(rounds_[g]));
        row.timing.firstFrameMs = firstFrameMs_[g];
        row.timing.readbackMedianMs = readbackMs_[g];
        row.coveredPixels = coveredPixels(images_[g]);
        const ExactImage* exact = results_.exactFor(row.cell);
        row.accuracy = measureAccuracy(images_[g], exact->result);
        if (autos_.count(g)) row.autoFigures = autoFiguresOf(g, row.cell);
        return row;
    }

    // An auto cell's figures: its decision's, the oracle's times, and its image against Phong.
    AutoFigures autoFiguresOf(std::size_t g, const BenchCell& cell) {
        AutoDrawings& a = autos_.at(g);
        a.figures.oracleTiming = summarise(std::move(oracleRounds_[g]));
        compareWithPhong(cell, images_[g], a.figures);
        return std::move(a.figures);
    }

    // Against Phong on the same backend: what the budget promises.
    void compareWithPhong(const BenchCell& cell, const Image& image, AutoFigures& figures) {
        const Image phong = renderers_[keyOf(cell)]->render(cellFrame(framing_, cell, config_));
        for (int y = 0; y < phong.height(); ++y)
            for (int x = 0; x < phong.width(); ++x) {
                const Rgba8 p = phong.at(x, y), q = image.at(x, y);
                if ((p.a > 0) != (q.a > 0))
                    ++figures.phongCoverageMismatch;
                else if (p.a > 0)
                    figures.phongLargest = std::max({figures.phongLargest, std::abs(p.r - q.r),
                                                     std::abs(p.g - q.g), std::abs(p.b - q.b)});
            }
    }

    // The cost model auto decides with on a backend, and that predicts every cell's frame.
    const choice::CostModel& costModel(render::BackendKind backend) {
        auto it = costModels_.find(backend);
        if (it == costModels_.end()) {
            const std::string driver = render::isGpu(backend) ? contexts_.get(backend).description()
                                                              : choice::cpuDriverDescription();
            it =
                costModels_
                    .emplace(backend, choice::costModelFor(render::toString(backend), driver).model)
                    .first;
        }
        return it->second;
    }

    struct AutoDrawings {
        Scene predictedScene, oracleScene;
        Frame predictedFrame, oracleFrame;
        std::unique_ptr<render::SceneRenderer> predicted, oracle;
        AutoFigures figures;
    };

    // The predicted choice (what `--mode auto` draws) and the oracle's, each timed.
    AutoDrawings decide(const BenchCell& cell, const Scene& scene) {
        AutoDrawings a;
        const Frame phongFrame = cellFrame(framing_, cell, config_);
        const choice::CostModel cost = costModel(cell.backend);
        auto start = Clock::now();
        const choice::AutoDecision predicted =
            choice::predictDrawings(scene, phongFrame, cell.budget, cost);
        a.figures.decideMs = millisecondsSince(start);
        const choice::DrawScene draw =
            render::drawSceneOn(cell.backend, optionsOf(cell), contexts_);
        start = Clock::now();
        const choice::AutoDecision oracle =
            choice::chooseDrawings(scene, phongFrame, cell.budget, cost, draw);
        a.figures.oracleDecideMs = millisecondsSince(start);
        a.predictedFrame = a.oracleFrame = phongFrame;
        a.predictedScene = withChoices(scene, a.predictedFrame, predicted.choices());
        a.oracleScene = withChoices(scene, a.oracleFrame, oracle.choices());
        a.figures.mix = predicted.mix();
        for (const choice::PrimitiveDecision& p : predicted.primitives)
            a.figures.bound = std::max(a.figures.bound, p.choice().bound);
        a.figures.oracleMix = oracle.mix();
        a.figures.oracleTriangles = a.oracleScene.triangleCount();
        return a; // its renderers are made where it stays (they keep a reference to the scenes)
    }

    // One cell's timed frames of a round.
    void timeFrames(const BenchCell& cell, render::SceneRenderer& renderer, const Frame& frame,
                    std::vector<double>& times) {
        if (render::isGpu(cell.backend)) {
            renderer.makeCurrent(); // egl and osmesa alternate
            // Untimed: one frame for another cell's framebuffer size; after another backend's
            // cells (a cpu cell leaves llvmpipe idle for up to seconds) frames for a while: the
            // first egl cell after the cpu ones measured a Phong sphere at 4.3 ms against
            // osmesa's 2.5 ms in every round, and 2.9 against 2.9 after 200 ms of frames (3
            // frames were not enough).
            const bool switched = previousBackend_ != cell.backend;
            const auto warm = Clock::now();
            do
                renderer.draw(frame);
            while (switched && millisecondsSince(warm) < config_.switchWarmupMs);
            for (int i = 0; i < config_.frames; ++i) {
                const auto start = Clock::now();
                renderer.draw(frame);
                times.push_back(millisecondsSince(start));
            }
        } else {
            for (int i = 0; i < config_.cpuFrames; ++i) {
                const auto start = Clock::now();
                renderer.draw(frame);
                times.push_back(millisecondsSince(start));
            }
        }
        previousBackend_ = cell.backend;
    }

    using RendererKey = std::pair<render::BackendKind, ref::RefPrecision>;
    static RendererKey keyOf(const BenchCell& cell) {
        return {cell.backend, render::isGpu(cell.backend) ? ref::RefPrecision::Double
                                                          : optionsOf(cell).reference.precision};
    }
    static render::BackendOptions optionsOf(const BenchCell& cell) {
        // cpu: highp is the double reference (what `--backend cpu` draws), mediump the IEEE
        // half emulation of the fragment shader.
        render::BackendOptions options;
        options.reference.precision = cell.precision == Precision::Mediump
                                          ? ref::RefPrecision::Half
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
    const Scene scene_; // the group's scene at its tessellation
    std::map<RendererKey, std::unique_ptr<render::SceneRenderer>> renderers_;
    std::map<std::size_t, AutoDrawings> autos_; // by the cell's place in the group
    // By the cell's place in the group: its rounds' frame times (and its oracle's), its first
    // frame and readback times, its image.
    std::vector<std::vector<std::vector<double>>> rounds_, oracleRounds_;
    std::vector<double> firstFrameMs_, readbackMs_;
    std::vector<Image> images_;
    std::optional<render::BackendKind> previousBackend_; // of the cell measured last
    std::map<render::BackendKind, choice::CostModel> costModels_;
};

} // namespace

double BenchRow::trianglesPerSecond() const {
    return timing.medianMs > 0.0 ? static_cast<double>(triangles) / (timing.medianMs * 1e-3) : 0.0;
}

double BenchRow::fragmentsPerSecond() const {
    return timing.medianMs > 0.0 ? static_cast<double>(coveredPixels) / (timing.medianMs * 1e-3)
                                 : 0.0;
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

bool isAtReferenceSize(const BenchConfig& config, const BenchCell& cell) {
    const Size size = referenceSize(config);
    return cell.size.width == size.width && cell.size.height == size.height;
}

bool isShown(const BenchConfig& config, const BenchCell& cell) {
    return cell.backend == shownBackend(config) && cell.precision == shownPrecision(config) &&
           isAtReferenceSize(config, cell);
}

int shownLightCount(const BenchScene& scene) {
    return scene.lightCounts.empty() ? 1 : scene.lightCounts.front(); // ascending
}

bool keepsImage(const BenchConfig& config, const BenchCell& cell) {
    return !cell.isAuto() && !config.scenes.empty() &&
           cell.scene.name == config.scenes.front().name && isShown(config, cell) &&
           cell.interpolation == Interpolation::Perspective &&
           cell.lights == shownLightCount(cell.scene);
}

std::vector<std::size_t> groupsOfShard(const std::vector<BenchGroup>& groups,
                                       const BenchPlan& plan) {
    if (!plan.groupSeconds) return shardByHash(groups.size(), plan.shard);
    std::vector<std::optional<double>> cost;
    for (const BenchGroup& group : groups) {
        const auto it = plan.groupSeconds->find(group.text());
        cost.push_back(it != plan.groupSeconds->end() ? std::optional<double>(it->second)
                                                      : std::nullopt);
    }
    return shardByCost(cost, plan.shard);
}

const ShardRecord* BenchResults::measuredBy(const BenchRow& row) const {
    return row.shard < shards.size() ? &shards[row.shard] : nullptr;
}

std::string keptImagePath(const BenchCell& cell) {
    std::string name = cell.label();
    std::replace_if(
        name.begin(), name.end(), [](char c) { return c == ' ' || c == ':'; }, '-');
    return "renders/" + name + ".png";
}

namespace {

// The scenes whose exact images a shard needs: those it measures a group of.
std::vector<const BenchScene*> scenesNeedingExact(const BenchConfig& config,
                                                  const std::vector<BenchGroup>& groups) {
    std::vector<const BenchScene*> scenes;
    for (const BenchScene& scene : config.scenes)
        if (std::any_of(groups.begin(), groups.end(),
                        [&](const BenchGroup& g) { return g.scene == scene.name; }))
            scenes.push_back(&scene);
    return scenes;
}

std::vector<BenchGroup> shardGroups(const BenchConfig& config, const BenchPlan& plan) {
    const std::vector<BenchGroup> all = benchGroups(config);
    std::vector<BenchGroup> mine;
    for (const std::size_t i : groupsOfShard(all, plan))
        mine.push_back(all[i]);
    return mine;
}

} // namespace

std::string exactImageStem(const std::string& scene, Size size, int lights) {
    return fmt::format("{}-{}x{}{}", scene, size.width, size.height,
                       lights != 1 ? fmt::format("-{}lights", lights) : "");
}

std::map<std::string, exact::ExactResult> readSharedExactImages(const BenchConfig& config,
                                                                const BenchPlan& plan) {
    std::map<std::string, exact::ExactResult> images;
    if (plan.exactDir.empty()) return images;
    for (const BenchScene* scene : scenesNeedingExact(config, shardGroups(config, plan)))
        for (const Size& size : sizesOf(*scene, config))
            for (int lights : scene->lightCounts)
                if (auto image = readExactFile(
                        plan.exactDir,
                        exactKeyOf(ExactImage{scene->name, size, lights, {}, 0.0}, config)))
                    images.emplace(exactImageStem(scene->name, size, lights), std::move(*image));
    return images;
}

namespace {

// The record of the shard this run measures: which groups, cut how.
ShardRecord startShardRecord(const BenchConfig& config, const BenchPlan& plan) {
    ShardRecord record;
    record.shard = plan.shard;
    record.split = plan.groupSeconds ? "durations" : "hash";
    record.groups = shardGroups(config, plan);
    return record;
}

bool measures(const ShardRecord& record, const BenchGroup& group) {
    return std::find(record.groups.begin(), record.groups.end(), group) != record.groups.end();
}

bool isAmong(const std::vector<const BenchScene*>& scenes, const BenchScene& scene) {
    return std::find(scenes.begin(), scenes.end(), &scene) != scenes.end();
}

// The progress bar's steps: every exact image, every auto cell's decision, every round of every
// measured cell.
int progressSteps(const BenchConfig& config, const std::vector<BenchCell>& cells,
                  const ShardRecord& record, const std::vector<const BenchScene*>& exactScenes) {
    int exactCount = 0, deciding = 0, measuredCells = 0;
    for (const BenchScene& scene : config.scenes)
        if (isAmong(exactScenes, scene))
            exactCount +=
                static_cast<int>(sizesOf(scene, config).size() * scene.lightCounts.size());
    for (const BenchCell& cell : cells)
        if (measures(record, groupOf(cell))) {
            ++measuredCells;
            if (cell.isAuto()) ++deciding;
        }
    return exactCount + deciding + measuredCells * config.repeats;
}

// The exact image of a scene at one size and light count: read from the shared folder where it
// is there, else computed.
ExactImage exactImageOf(const BenchScene& scene, const Scene& framing, Size size, int lights,
                        const BenchConfig& config, const BenchPlan& plan,
                        const std::function<void(const std::string&)>& step) {
    BenchCell cell{scene,
                   ShadingMode::Phong,
                   0,
                   render::BackendKind::Exact,
                   Precision::Highp,
                   Interpolation::Perspective,
                   size,
                   lights};
    ExactImage exact{scene.name, size, lights, {}, 0.0};
    const ExactKey key = exactKeyOf(exact, config);
    const auto shared = plan.sharedExact.find(exactImageStem(scene.name, size, lights));
    const bool read = shared != plan.sharedExact.end();
    step(fmt::format("exact {} {}x{}{}{}", scene.name, size.width, size.height,
                     lights != 1 ? fmt::format(" {} lights", lights) : "", read ? " (read)" : ""));
    if (read) {
        exact.result = shared->second; // its seconds stay 0: not computed here
    } else {
        const auto exactStart = Clock::now();
        exact::ExactOptions options;
        options.samplesPerAxis = config.exactSamples;
        exact.result =
            exact::renderExactDetailed(framing, cellFrame(framing, cell, config), options);
        exact.renderSeconds = millisecondsSince(exactStart) * 1e-3;
        // For the shards still to come (each file lands whole: a shard beside this one reads
        // the whole image or none).
        if (!plan.exactDir.empty())
            writeFileInside(plan.exactDir, exactFileName(key), encodeExactFile(key, exact.result));
    }
    return exact;
}

// The indices of the cells of one scene at one tessellation: the group measured together.
std::vector<std::size_t> cellsOfGroup(const std::vector<BenchCell>& cells, const BenchScene& scene,
                                      int tessellation) {
    std::vector<std::size_t> group;
    for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i].scene.name == scene.name && cells[i].tessellation == tessellation)
            group.push_back(i);
    return group;
}

// A scene's groups that the shard measures, each timed as a whole for --durations.
void measureGroupsOf(const BenchScene& scene, const Scene& framing,
                     const std::vector<BenchCell>& cells, const BenchConfig& config,
                     render::GpuContexts& contexts,
                     const std::function<void(const std::string&)>& step, ShardRecord& record,
                     BenchResults& results) {
    for (int tessellation : scene.tessellations) {
        if (!measures(record, {scene.name, tessellation})) continue;
        const std::vector<std::size_t> group = cellsOfGroup(cells, scene, tessellation);
        if (group.empty()) continue;
        const auto groupStart = Clock::now();
        GroupRunner(config, cells, group, framing, results, contexts, step).run();
        record.groupSeconds.push_back(millisecondsSince(groupStart) * 1e-3);
    }
}

} // namespace

BenchResults runBench(const BenchConfig& config, const BenchPlan& plan,
                      const ProgressCallback& progress) {
    // Mesa's on-disk shader cache would turn a first frame's compilation into a file read on
    // every run after the first; the first-frame time is meant to include compiling.
    ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    const auto start = Clock::now();
    BenchResults results;
    results.config = config;
    results.provenance = startProvenance();
    const std::vector<BenchCell> cells = expandMatrix(config);

    // The shard's groups, and the scenes they need the exact images of.
    ShardRecord record = startShardRecord(config, plan);
    const std::vector<const BenchScene*> exactScenes = scenesNeedingExact(config, record.groups);

    const int total = progressSteps(config, cells, record, exactScenes);
    int done = 0;
    const std::function<void(const std::string&)> step = [&](const std::string& label) {
        if (progress) progress(done, total, label);
        ++done;
    };

    render::GpuContexts contexts;
    for (const BenchScene& scene : config.scenes) {
        if (!isAmong(exactScenes, scene)) continue;
        const Scene framing = framingScene(scene);
        for (const Size& size : sizesOf(scene, config))
            for (int lights : scene.lightCounts)
                results.exactImages.push_back(
                    exactImageOf(scene, framing, size, lights, config, plan, step));
        measureGroupsOf(scene, framing, cells, config, contexts, step, record, results);
    }
    results.provenance.drivers["cpu"] =
        "shadelab's reference pipeline (double; mediump: IEEE half emulation)";
    results.totalSeconds = millisecondsSince(start) * 1e-3;
    record.provenance = results.provenance;
    record.totalSeconds = results.totalSeconds;
    results.shards.push_back(std::move(record));
    if (progress) progress(total, total, "done");
    return results;
}

} // namespace shadelab::bench
