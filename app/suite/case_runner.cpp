#include "suite/case_runner.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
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
#include "suite/attachments.h"

namespace shadelab::suite {
namespace {

constexpr std::uintmax_t kMaxGoldenBytes = 512u << 20;

const char* statusOf(CompareVerdict verdict) {
    return verdict == CompareVerdict::Fail   ? "fail"
           : verdict == CompareVerdict::Warn ? "warn"
                                             : "pass";
}

std::filesystem::path goldenPath(const CaseRequest& request) {
    return std::filesystem::path(request.goldenFolder) / request.golden;
}

// Stores `drawn` as the case's golden; returns where.
std::string writeGolden(const CaseRequest& request, const Image& drawn) {
    const std::string golden = goldenPath(request).string();
    writeFileInside(request.goldenFolder, request.golden, encodePng(drawn, golden));
    return golden;
}

// The case's golden, of the size of `drawn`. Inside the goldens folder, no link followed: a
// golden is a file someone committed.
Image readGolden(const CaseRequest& request, const Image& drawn) {
    const std::string golden = goldenPath(request).string();
    const auto bytes =
        readFileInsideIfThere(request.goldenFolder, request.golden, kMaxGoldenBytes, golden);
    if (!bytes)
        throw Error("no golden {}: write it with suite run --update-goldens, and review it",
                    golden);
    Image image = decodeImage(*bytes, golden);
    if (image.width() != drawn.width() || image.height() != drawn.height())
        throw Error("golden {} is {}x{}, the case draws {}x{}: write it again with "
                    "suite run --update-goldens, "
                    "and review it",
                    golden, image.width(), image.height(), drawn.width(), drawn.height());
    return image;
}

// What a comparison that did not pass says of itself.
std::string failureDetail(const CompareResult& result) {
    return fmt::format("max error {:.4g} / 255 at ({}, {}); {} pixels ({:.4g}%) over the "
                       "fail threshold, {} over the warn threshold",
                       result.maxError, result.maxX, result.maxY, result.failingPixels,
                       result.failingPercent(), result.warningPixels);
}

// A failed comparison's pictures: the heat map where the request says, and the two images
// compared beside it (attachments.h), for report.html.
void writeFailureImages(const CaseRequest& request, const Image& drawn, const Image& expected,
                        const Image& heatmap) {
    const std::string& name = request.suiteCase.name;
    for (const auto& [file, image] :
         {std::pair<std::string, const Image*>{request.heatmap, &heatmap},
          {actualFile(name), &drawn},
          {expectedFile(name), &expected}}) {
        const std::filesystem::path path = std::filesystem::path(request.folder) / file;
        writeFileInside(request.folder, file, encodePng(*image, path.string()));
    }
}

// The test-only fault: "abort:CASE" or "sleep:CASE" from SHADELAB_SUITE_WORKER_FAULT.
// "" or the detail of a failure the fault forces on this run of the case: fail-every:K:CASE
// fails its attempts 0, K, 2K, ... (one run in K: a flake that --reruns finds, or with K = 1 a
// failure that stays); fail-random:P:SEED:CASE fails an attempt with probability P, drawn from
// SEED and the attempt (the same each time the same seed is run).
std::string injectFault(const std::string& name, int attempt) {
    const char* fault = std::getenv("SHADELAB_SUITE_WORKER_FAULT");
    if (!fault) return "";
    const std::string text = fault;
    if (text == "abort:" + name) std::abort();
    if (text == "sleep:" + name) std::this_thread::sleep_for(std::chrono::hours(1));
    unsigned every = 0;
    char caseName[256] = {};
    if (std::sscanf(fault, "fail-every:%u:%255s", &every, caseName) == 2 && every > 0 &&
        name == caseName && attempt % static_cast<int>(every) == 0)
        return fmt::format("test-only fault: fails one run in {} (attempt {})", every, attempt);
    double rate = 0.0;
    unsigned long long seed = 0;
    if (std::sscanf(fault, "fail-random:%lf:%llu:%255s", &rate, &seed, caseName) == 3 &&
        name == caseName) {
        std::mt19937_64 draw(seed * 1'000'003ULL + static_cast<unsigned long long>(attempt));
        if (std::uniform_real_distribution<double>(0.0, 1.0)(draw) < rate)
            return fmt::format("test-only fault: fails at random, rate {} (attempt {})", rate,
                               attempt);
    }
    return "";
}

// FNV-1a over both images' sizes and bytes, as 16 hex digits.
std::string imagesHash(const Image& a, const Image& b) {
    std::uint64_t hash = 14695981039346656037ULL;
    const auto add = [&](const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i)
            hash = (hash ^ bytes[i]) * 1099511628211ULL;
    };
    for (const Image* image : {&a, &b}) {
        const int size[2] = {image->width(), image->height()};
        add(size, sizeof size);
        add(image->data(), image->byteCount());
    }
    return fmt::format("{:016x}", hash);
}

// A line to the runner; a runner that stopped listening ends the worker.
void writeLine(int fd, const std::string& line) {
    if (writeAll(fd, line.data(), line.size()) != 0)
        throw Error("suite worker: the runner stopped listening");
}

} // namespace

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
    if (const auto held = renderers_.find(backend); held != renderers_.end()) return *held->second;
    const render::BackendKind kind = render::parseBackendName(backend, "backend");
    // A third EGL driver closes another (GpuContexts), its renderers first.
    contexts_.makeRoomFor(
        kind, [&](render::BackendKind closed) { renderers_.erase(render::toString(closed)); });
    // Made before it is kept: a backend that cannot start leaves no empty entry behind.
    auto renderer = render::makeSceneRenderer(kind, scene, {}, &contexts_);
    return *(renderers_[backend] = std::move(renderer));
}

CaseOutcome CaseRunner::run(const CaseRequest& request) {
    const auto start = std::chrono::steady_clock::now();
    CaseOutcome outcome;
    outcome.name = request.suiteCase.name;
    try {
        std::string warnings;
        const Scene& scene = sceneFor(request.suiteCase, warnings);
        drawAndCompare(request, scene, outcome);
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

void CaseRunner::drawAndCompare(const CaseRequest& request, const Scene& scene,
                                CaseOutcome& outcome) {
    const SuiteCase& c = request.suiteCase;
    const RenderSettings settings = c.settings();
    const Frame frame = resolveFrame(scene, settings);
    render::SceneRenderer& first = rendererFor(c.backend, scene);
    outcome.driver = first.description();
    const Image a = first.render(frame);
    if (c.againstGolden() && request.updateGolden) {
        outcome.status = "pass";
        outcome.detail = "golden written: " + writeGolden(request, a);
        return;
    }
    const Image b =
        c.againstGolden() ? readGolden(request, a) : rendererFor(c.against, scene).render(frame);
    if (request.hashImages) outcome.imageHash = imagesHash(a, b);
    const Rgba8 background = ref::writeColor(settings.background);
    const CompareResult result = compareImages(a, b, c.thresholds, background);
    outcome.status = statusOf(result.verdict);
    if (result.verdict != CompareVerdict::Pass) outcome.detail = failureDetail(result);
    if (result.verdict == CompareVerdict::Fail && !request.heatmap.empty())
        writeFailureImages(request, a, b, differenceHeatmap(a, b, background));
    outcome.comparison = result;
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
                contexts_.makeRoomFor(kind); // no renderers yet to close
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
        out,
        readyLine(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const CaseRequest request = requestFrom(nlohmann::json::parse(line));
        const std::string forced = injectFault(request.suiteCase.name, request.attempt);
        CaseOutcome outcome = runner.run(request);
        if (!forced.empty()) outcome.status = "fail", outcome.detail = forced;
        // vary:CASE, a test-only fault: the case's images differ from one worker to the next.
        const char* fault = std::getenv("SHADELAB_SUITE_WORKER_FAULT");
        if (fault && fault == "vary:" + request.suiteCase.name)
            outcome.imageHash = fmt::format("{}-{}", outcome.imageHash, ::getpid());
        writeLine(out, protocolLine(toJson(outcome)));
    }
    return 0;
}

} // namespace shadelab::suite
