// shadelab bench: the speed-for-accuracy trade, measured (app/bench/). Times every cell of a
// matrix, compares its image with the exact one, writes the table as CSV and JSON, the
// charts and the contact sheet, and optionally a Markdown report (docs/trade.md).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>

#include "bench/bench_figures.h"
#include "bench/bench_report.h"
#include "bench/bench_run.h"
#include "bench/bench_table.h"
#include "bench/progress.h"
#include "cli/commands.h"
#include "cli/render_options.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/suggest.h"
#include "core/files.h"
#include "core/image_io.h"
#include "render/scene_renderer.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ','))
        if (!item.empty()) items.push_back(item);
    return items;
}

int parsePositive(const std::string& option, const std::string& text, int maximum) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || stop != end || value < 1 || value > maximum)
        throw Error("{} '{}': expected whole numbers from 1 to {}", option, text, maximum);
    return value;
}

struct BenchCommand {
    bool quick = false;
    std::string out = ".";
    std::optional<std::string> scenes, modes, tessellations, lights, backends, precisions, sizes, markdown, budgets;
    std::optional<int> frames, repeats, samples;
    std::optional<double> shininess;
    std::optional<std::string> from;
    std::string chartFormat = "png,svg";
    bool outGiven = false;
    bool noProgress = false;

    bench::BenchConfig config() const {
        bench::BenchConfig c = quick ? bench::quickConfig() : bench::fullConfig();
        if (scenes) {
            c.scenes.clear();
            for (const std::string& name : splitList(*scenes)) c.scenes.push_back(bench::benchScene(name));
            if (c.scenes.empty()) throw Error("--scenes '{}': name at least one scene", *scenes);
        }
        if (tessellations) {
            std::vector<int> ladder;
            for (const std::string& t : splitList(*tessellations))
                ladder.push_back(parsePositive("--tessellations", t, 4096));
            if (ladder.empty()) throw Error("--tessellations '{}': name at least one", *tessellations);
            for (bench::BenchScene& scene : c.scenes) {
                const int minimum = scene.kind == AnalyticSurface::Kind::Plane    ? 1
                                    : scene.kind == AnalyticSurface::Kind::Teapot ? 2
                                                                                  : 4;
                for (int t : ladder)
                    if (t < minimum || (scene.kind == AnalyticSurface::Kind::Teapot && t > 512))
                        throw Error("--tessellations {}: out of range for the {}", t, scene.name);
                scene.tessellations = ladder;
            }
        }
        if (lights) {
            std::vector<int> counts;
            for (const std::string& n : splitList(*lights)) counts.push_back(parsePositive("--lights", n, 16));
            if (counts.empty()) throw Error("--lights '{}': name at least one light count", *lights);
            std::sort(counts.begin(), counts.end());
            counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
            for (bench::BenchScene& scene : c.scenes) scene.lightCounts = counts;
        }
        if (modes) {
            c.modes.clear();
            bool autoMode = false;
            for (const std::string& m : splitList(*modes)) {
                if (m == "auto") autoMode = true;
                else c.modes.push_back(bench::parseMode(m, "--modes"));
            }
            if (c.modes.empty() && !autoMode) throw Error("--modes '{}': name at least one mode", *modes);
            if (!autoMode) {
                if (budgets) throw Error("--budgets {}: --modes '{}' has no auto", *budgets, *modes);
                c.budgets.clear();
            } else if (c.budgets.empty()) {
                c.budgets = {2};
            }
        }
        if (budgets) {
            c.budgets.clear();
            for (const std::string& e : splitList(*budgets)) c.budgets.push_back(parsePositive("--budgets", e, 255));
            if (c.budgets.empty()) throw Error("--budgets '{}': name at least one budget", *budgets);
            std::sort(c.budgets.begin(), c.budgets.end());
            c.budgets.erase(std::unique(c.budgets.begin(), c.budgets.end()), c.budgets.end());
        }
        if (backends) {
            c.backends.clear();
            for (const std::string& b : splitList(*backends)) c.backends.push_back(bench::parseBackend(b, "--backends"));
            if (c.backends.empty()) throw Error("--backends '{}': name at least one backend", *backends);
        }
        if (precisions) {
            c.precisions.clear();
            for (const std::string& p : splitList(*precisions))
                c.precisions.push_back(bench::parsePrecision(p, "--precisions"));
            if (c.precisions.empty()) throw Error("--precisions '{}': name at least one", *precisions);
        }
        if (sizes) {
            c.sizes.clear();
            for (const std::string& s : splitList(*sizes)) c.sizes.push_back(bench::parseSize(s, "--sizes"));
            if (c.sizes.empty()) throw Error("--sizes '{}': name at least one size", *sizes);
            for (bench::BenchScene& scene : c.scenes) scene.sizes.clear();
        }
        if (frames) c.frames = parsePositive("--frames", std::to_string(*frames), 100000);
        if (repeats) c.repeats = parsePositive("--repeats", std::to_string(*repeats), 1000);
        if (samples) c.exactSamples = parsePositive("--samples", std::to_string(*samples), 64);
        if (shininess) {
            if (!(std::isfinite(*shininess) && *shininess >= 0.0))
                throw Error("--shininess {}: must be a finite number >= 0", *shininess);
            c.shininess = static_cast<float>(*shininess);
        }
        return c;
    }

    // --chart-format: png, svg or both (comma-separated).
    bench::ChartFormats chartFormats() const {
        bench::ChartFormats formats{.png = false, .svg = false};
        for (const std::string& name : splitList(chartFormat)) {
            if (const std::string refusal = notOneOf(name, {"png", "svg"}); !refusal.empty())
                throw Error("--chart-format: {}", refusal);
            (name == "png" ? formats.png : formats.svg) = true;
        }
        if (!formats.png && !formats.svg) throw Error("--chart-format '{}': name png, svg or both", chartFormat);
        return formats;
    }

    static void prepareOut(const std::string& out) {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec || !fs::is_directory(out))
            throw Error("--out {}: cannot create the folder{}", out, ec ? ": " + ec.message() : "");
        if (::access(out.c_str(), W_OK) != 0) throw Error("--out {}: the folder is not writable", out);
    }

    // --from: the charts and the report again from an earlier run's bench.json, nothing
    // measured. The contact sheet and the exact images need the renders, which the JSON does
    // not hold: they stay as they are.
    int redraw(bench::ChartFormats formats) const {
        const std::pair<const char*, bool> measuring[] = {
            {"--quick", quick},           {"--scenes", bool(scenes)},   {"--modes", bool(modes)}, {"--budgets", bool(budgets)},
            {"--tessellations", bool(tessellations)}, {"--lights", bool(lights)}, {"--backends", bool(backends)},
            {"--precisions", bool(precisions)}, {"--sizes", bool(sizes)}, {"--frames", bool(frames)},
            {"--repeats", bool(repeats)}, {"--samples", bool(samples)}, {"--shininess", bool(shininess)}};
        for (const auto& [option, given] : measuring)
            if (given) throw Error("--from: cannot be combined with {} (the matrix is the file's)", option);
        const std::vector<std::uint8_t> text = readRegularFile(*from, std::uintmax_t{1} << 30, "--from " + *from);
        bench::BenchResults results;
        try {
            results = bench::resultsFromJson(nlohmann::json::parse(text.begin(), text.end()));
        } catch (const nlohmann::json::exception& e) {
            throw Error("--from {}: not a bench.json: {}", *from, e.what());
        } catch (const Error& e) {
            throw Error("--from {}: not a bench.json: {}", *from, e.what());
        }
        if (results.rows.empty()) throw Error("--from {}: the file has no rows", *from);
        // By default next to the file, where its pictures are.
        fs::path dir = outGiven ? fs::path(out) : fs::path(*from).parent_path();
        if (dir.empty()) dir = ".";
        prepareOut(dir.string());
        const bench::Figures figures = bench::drawFigures(results, formats);
        FileSet files; // the charts and the report land together or not at all
        for (const auto& [name, bytes] : figures.files) files.stage(dir / name, bytes);
        if (markdown) files.stage(*markdown, bench::markdownReport(results, dir, fs::path(*markdown), formats));
        files.commit();
        std::cout << fmt::format("{} cells from {}: redrew", results.rows.size(), *from);
        for (std::size_t i = 0; i < figures.files.size(); ++i)
            std::cout << (i ? ", " : " ") << (dir / figures.files[i].first).string();
        std::cout << (markdown ? " and " + *markdown : std::string()) << '\n';
        std::cerr << "shadelab bench --from: the contact sheet and exact/ need the renders, which bench.json "
                     "does not hold: not redrawn\n";
        return kExitOk;
    }

    int run() const {
        if (markdown && fs::path(*markdown).extension() != ".md")
            throw Error("--markdown {}: the report must be a .md file", *markdown);
        const bench::ChartFormats formats = chartFormats(); // refused before anything is read or run
        if (from) return redraw(formats);
        const bench::BenchConfig c = config();
        // What can fail is tried before the long run: the output folder, every GPU backend.
        prepareOut(out);
        {
            render::GpuContexts probe; // started and stopped: the run starts its own
            for (BackendKind backend : c.backends)
                if (render::isGpu(backend)) probe.get(backend);
        }
        const std::size_t cellCount = bench::expandMatrix(c).size();
        std::cerr << fmt::format("shadelab bench: {} cells, {} round(s) each, into {}\n", cellCount,
                                 c.repeats, fs::path(out).string());
        bench::ProgressBar bar(!noProgress);
        const bench::BenchResults results = bench::runBench(
            c, [&](int done, int total, const std::string& label) { bar.update(done, total, label); });
        bar.finish();

        // Everything is computed before anything is written; each file lands whole.
        const fs::path dir(out);
        const bench::Figures figures = bench::drawFigures(results, formats);
        // The results, their pictures and the report land together or not at all.
        FileSet files;
        files.stage(dir / "bench.csv", bench::csvText(results));
        files.stage(dir / "bench.json", bench::jsonDocument(results).dump(1) + "\n");
        for (const auto& [name, bytes] : figures.files) files.stage(dir / name, bytes);
        for (const bench::ExactImage& exact : results.exactImages) {
            const fs::path path = dir / "exact" / fmt::format("{}-{}x{}{}.png", exact.scene, exact.size.width, exact.size.height,
                                                              exact.lights != 1 ? fmt::format("-{}lights", exact.lights) : "");
            files.stage(path, encodePng(exact.result.color, path.string()));
        }
        if (markdown) files.stage(*markdown, bench::markdownReport(results, dir, fs::path(*markdown), formats));
        files.commit();
        std::cout << fmt::format("{} cells in {:.0f} s: wrote {} (bench.csv, bench.json", results.rows.size(),
                                 results.totalSeconds, dir.string());
        for (const auto& [name, bytes] : figures.files) std::cout << ", " << name;
        std::cout << ")" << (markdown ? " and " + *markdown : std::string()) << '\n';
        return kExitOk;
    }
};

} // namespace

Command addBenchCommand(CLI::App& app) {
    auto command = std::make_shared<BenchCommand>();
    CLI::App* sub = app.add_subcommand(
        "bench", "measure the speed-for-accuracy trade: time and error against the exact image of "
                 "every mode x tessellation x backend x precision x size");
    sub->add_flag("--quick", command->quick,
                  "a small matrix: the sphere, the textured plane, the flat facet and the sphere with 1 "
                  "and 4 lights, on egl and cpu, at 320x240 (docs/usage.md: about 20 s)");
    sub->add_option("--out", command->out, "folder for bench.csv, bench.json, the PNGs, and exact/ (the exact images)")
        ->type_name("DIR")
        ->capture_default_str();
    sub->add_option("--markdown", command->markdown,
                    "also write a Markdown report (docs/trade.md) linking the PNGs in --out")
        ->type_name("FILE");
    sub->add_option("--scenes", command->scenes,
                    "comma-separated: sphere, torus, plane, teapot, facet (flat's exact case), lights "
                    "(the sphere with 1, 2, 4 and 8 lights)");
    sub->add_option("--modes", command->modes,
                    "comma-separated: flat, gouraud, phong, auto (--mode auto at each of --budgets; default: all)");
    sub->add_option("--budgets", command->budgets,
                    "comma-separated error budgets E (1 to 255 steps) of the auto cells (default 1,2,4,8; "
                    "--quick: 2)");
    sub->add_option("--tessellations", command->tessellations,
                    "comma-separated, for every scene (default: each scene's own ladder)");
    sub->add_option("--lights", command->lights,
                    "comma-separated light counts (1 to 16) for every scene (default: 1; the lights scene 1,2,4,8)");
    sub->add_option("--backends", command->backends, "comma-separated: egl, osmesa, cpu");
    sub->add_option("--precisions", command->precisions, "comma-separated: highp, mediump");
    sub->add_option("--sizes", command->sizes, "comma-separated WxH list");
    sub->add_option("--frames", command->frames, "timed GPU frames per cell and round");
    sub->add_option("--repeats", command->repeats, "rounds over the cells");
    sub->add_option("--samples", command->samples, "the exact image's N x N samples per pixel");
    sub->add_option("--shininess", command->shininess, "Phong exponent of every scene (default 32)");
    sub->add_option("--from", command->from,
                    "redraw the charts (and --markdown's report) from an earlier run's bench.json, "
                    "measuring nothing; --out defaults to the file's folder")
        ->type_name("FILE");
    sub->add_option("--chart-format", command->chartFormat,
                    "png, svg or png,svg: the charts' files (the contact sheet is a PNG in either)")
        ->capture_default_str();
    sub->add_flag("--no-progress", command->noProgress, "no progress bar even on a terminal");
    CLI::Option* outOption = sub->get_option("--out");
    return [command, sub, outOption]() {
        if (!sub->parsed()) return -1;
        command->outGiven = outOption->count() > 0;
        return command->run();
    };
}

} // namespace shadelab::cli
