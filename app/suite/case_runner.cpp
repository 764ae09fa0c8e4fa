#include "suite/case_runner.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/files.h"
#include "core/image_io.h"
#include "core/inside.h"
#include "core/text.h"
#include "ref/color_output.h"
#include "scene/gltf_loader.h"
#include "scene/procedural_scene.h"
#include "shading/frame.h"

namespace shadelab::suite {
namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxGoldenBytes = 512u << 20;

json comparisonJson(const CompareResult& r) {
    json j = {{"width", r.width},
              {"height", r.height},
              {"max_error", r.maxError},
              {"max_x", r.maxX},
              {"max_y", r.maxY},
              {"mean_error", r.meanError},
              {"rmse", r.rmse},
              {"psnr", numberJson(r.psnr)},
              {"failing_pixels", r.failingPixels},
              {"warning_pixels", r.warningPixels},
              {"verdict", toString(r.verdict)}};
    if (r.coveredOnlyInA) j["only_first"] = *r.coveredOnlyInA;
    if (r.coveredOnlyInB) j["only_second"] = *r.coveredOnlyInB;
    return j;
}

CompareResult comparisonFrom(const json& j) {
    CompareResult r;
    r.width = j.at("width").get<int>();
    r.height = j.at("height").get<int>();
    r.maxError = j.at("max_error").get<double>();
    r.maxX = j.at("max_x").get<int>();
    r.maxY = j.at("max_y").get<int>();
    r.meanError = j.at("mean_error").get<double>();
    r.rmse = j.at("rmse").get<double>();
    r.psnr = numberFromJson(j.at("psnr"));
    r.failingPixels = j.at("failing_pixels").get<std::size_t>();
    r.warningPixels = j.at("warning_pixels").get<std::size_t>();
    const std::string verdict = j.at("verdict").get<std::string>();
    if (verdict == toString(CompareVerdict::Fail))
        r.verdict = CompareVerdict::Fail;
    else if (verdict == toString(CompareVerdict::Warn))
        r.verdict = CompareVerdict::Warn;
    else if (verdict == toString(CompareVerdict::Pass))
        r.verdict = CompareVerdict::Pass;
    else
        throw Error("suite worker: a comparison of verdict '{}'",
                    excerpt(verdict)); // never read as a pass
    if (j.contains("only_first")) r.coveredOnlyInA = j["only_first"].get<std::size_t>();
    if (j.contains("only_second")) r.coveredOnlyInB = j["only_second"].get<std::size_t>();
    return r;
}

const char* statusOf(CompareVerdict verdict) {
    return verdict == CompareVerdict::Fail   ? "fail"
           : verdict == CompareVerdict::Warn ? "warn"
                                             : "pass";
}

// The test-only fault: "abort:CASE" or "sleep:CASE" from SHADELAB_SUITE_WORKER_FAULT.
void injectFault(const std::string& name) {
    const char* fault = std::getenv("SHADELAB_SUITE_WORKER_FAULT");
    if (!fault) return;
    const std::string text = fault;
    if (text == "abort:" + name) std::abort();
    if (text == "sleep:" + name) std::this_thread::sleep_for(std::chrono::hours(1));
}

// A line to the runner; a runner that stopped listening ends the worker.
void writeLine(int fd, const std::string& line) {
    if (writeAll(fd, line.data(), line.size()) != 0)
        throw Error("suite worker: the runner stopped listening");
}

} // namespace

json toJson(const CaseRequest& r) {
    return {{"case", r.suiteCase},  {"folder", r.folder},
            {"heatmap", r.heatmap}, {"golden_folder", r.goldenFolder},
            {"golden", r.golden},   {"update_golden", r.updateGolden}};
}

CaseRequest requestFrom(const json& j) {
    try {
        return {.suiteCase = j.at("case").get<SuiteCase>(),
                .folder = j.at("folder").get<std::string>(),
                .heatmap = j.at("heatmap").get<std::string>(),
                .goldenFolder = j.at("golden_folder").get<std::string>(),
                .golden = j.at("golden").get<std::string>(),
                .updateGolden = j.at("update_golden").get<bool>()};
    } catch (const json::exception& e) {
        throw Error("suite worker: a malformed request: {}", e.what());
    }
}

json toJson(const CaseOutcome& o) {
    json j = {{"name", o.name},
              {"status", o.status},
              {"detail", o.detail},
              {"driver", o.driver},
              {"seconds", o.seconds}};
    if (o.comparison) j["comparison"] = comparisonJson(*o.comparison);
    return j;
}

CaseOutcome outcomeFrom(const json& j) {
    try {
        CaseOutcome o;
        o.name = j.at("name").get<std::string>();
        o.status = j.at("status").get<std::string>();
        o.detail = j.at("detail").get<std::string>();
        o.driver = j.at("driver").get<std::string>();
        o.seconds = j.at("seconds").get<double>();
        if (j.contains("comparison")) o.comparison = comparisonFrom(j["comparison"]);
        if (o.status != "pass" && o.status != "warn" && o.status != "fail")
            throw Error("suite worker: an outcome of status '{}'", o.status);
        return o;
    } catch (const json::exception& e) {
        throw Error("suite worker: a malformed outcome: {}", e.what());
    }
}

CaseRunner::CaseRunner() = default;
CaseRunner::~CaseRunner() {
    renderers_.clear(); // before the contexts they draw on
}

const Scene& CaseRunner::sceneFor(const SuiteCase& c, std::string& warnings) {
    const std::string key = c.procedural.empty() ? "file:" + c.path : "procedural:" + c.procedural;
    if (key != sceneKey_ || !scene_) {
        renderers_.clear();
        scene_.reset();
        sceneKey_.clear();
        sceneWarnings_.clear();
        if (c.procedural.empty()) {
            LoadedScene loaded = loadGltf(c.path);
            for (const std::string& warning : loaded.warnings)
                sceneWarnings_ += (sceneWarnings_.empty() ? "" : "; ") + printable(warning);
            scene_ = std::make_unique<Scene>(std::move(loaded.scene));
        } else {
            scene_ = std::make_unique<Scene>(proceduralScene(c.procedural));
        }
        sceneKey_ = key;
    }
    warnings = sceneWarnings_;
    return *scene_;
}

render::SceneRenderer& CaseRunner::rendererFor(const std::string& backend, const Scene& scene) {
    auto& renderer = renderers_[backend];
    if (!renderer)
        renderer = render::makeSceneRenderer(render::parseBackendName(backend, "backend"), scene,
                                             {}, &contexts_);
    return *renderer;
}

CaseOutcome CaseRunner::run(const CaseRequest& request) {
    const SuiteCase& c = request.suiteCase;
    const auto start = std::chrono::steady_clock::now();
    CaseOutcome outcome;
    outcome.name = c.name;
    try {
        std::string warnings;
        const Scene& scene = sceneFor(c, warnings);
        const RenderSettings settings = c.settings();
        const Frame frame = resolveFrame(scene, settings);
        render::SceneRenderer& first = rendererFor(c.backend, scene);
        outcome.driver = first.description();
        const Image a = first.render(frame);
        const Rgba8 background = ref::writeColor(settings.background);
        const std::filesystem::path golden =
            std::filesystem::path(request.goldenFolder) / request.golden;
        if (c.againstGolden() && request.updateGolden) {
            writeFileInside(request.goldenFolder, request.golden, encodePng(a, golden.string()));
            outcome.status = "pass";
            outcome.detail = "golden written: " + golden.string();
        } else {
            Image b;
            if (c.againstGolden()) {
                // Inside the goldens folder, no link followed: a golden is a file someone
                // committed.
                const auto bytes = readFileInsideIfThere(request.goldenFolder, request.golden,
                                                         kMaxGoldenBytes, golden.string());
                if (!bytes)
                    throw Error(
                        "no golden {}: write it with suite run --update-goldens, and review it",
                        golden.string());
                b = decodeImage(*bytes, golden.string());
                if (b.width() != a.width() || b.height() != a.height())
                    throw Error("golden {} is {}x{}, the case draws {}x{}: write it again with "
                                "suite run --update-goldens, "
                                "and review it",
                                golden.string(), b.width(), b.height(), a.width(), a.height());
            } else {
                b = rendererFor(c.against, scene).render(frame);
            }
            const CompareResult result = compareImages(a, b, c.thresholds, background);
            outcome.status = statusOf(result.verdict);
            if (result.verdict != CompareVerdict::Pass)
                outcome.detail =
                    fmt::format("max error {:.4g} / 255 at ({}, {}); {} pixels ({:.4g}%) over the "
                                "fail threshold, {} over the warn threshold",
                                result.maxError, result.maxX, result.maxY, result.failingPixels,
                                result.failingPercent(), result.warningPixels);
            if (result.verdict == CompareVerdict::Fail && !request.heatmap.empty()) {
                const std::filesystem::path heatmap =
                    std::filesystem::path(request.folder) / request.heatmap;
                writeFileInside(request.folder, request.heatmap,
                                encodePng(differenceHeatmap(a, b, background), heatmap.string()));
            }
            outcome.comparison = result;
        }
        if (!warnings.empty()) outcome.detail += (outcome.detail.empty() ? "" : "; ") + warnings;
    } catch (const Error& e) {
        outcome.status = "fail";
        outcome.comparison.reset();
        outcome.detail = e.what();
    }
    outcome.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return outcome;
}

void CaseRunner::startBackends(const std::vector<std::string>& backends) {
    // Every case compares through OpenImageIO: its module (and the libraries it brings, a
    // third of a second here) is opened now.
    (void)imageLibraryVersion();
    for (const std::string& name : backends) {
        try {
            const render::BackendKind kind = render::parseBackendName(name, "--backends");
            if (!render::isGpu(kind)) continue;
            // The context, and a small sphere and a small textured plane drawn in each mode: the
            // driver's first compile and the plain and textured programs then belong to the
            // worker's start, not to whichever case comes first (which made the durations a
            // shard split is cut by depend on how many workers measured them).
            for (const char* spec : {"sphere:8", "plane:1"}) {
                const Scene warmUp = proceduralScene(spec);
                const auto renderer = render::makeSceneRenderer(kind, warmUp, {}, &contexts_);
                for (ShadingMode mode : kAllShadingModes) {
                    RenderSettings settings;
                    settings.width = settings.height = 8;
                    settings.mode = mode;
                    renderer->render(resolveFrame(warmUp, settings));
                }
            }
        } catch (const Error&) {
            // The first case on it says why, as its outcome.
        }
    }
}

int runWorker(std::istream& in, int out, const std::vector<std::string>& backends) {
    const auto start = std::chrono::steady_clock::now();
    CaseRunner runner;
    runner.startBackends(backends);
    writeLine(
        out, json{{"ready",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}}
                     .dump() +
                 '\n');
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const CaseRequest request = requestFrom(json::parse(line));
        injectFault(request.suiteCase.name);
        writeLine(out, toJson(runner.run(request)).dump() + '\n');
    }
    return 0;
}

} // namespace shadelab::suite
