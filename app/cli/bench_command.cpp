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
#include <set>

#include <unistd.h>

#include <fmt/format.h>

#include "bench/bench_figures.h"
#include "bench/bench_merge.h"
#include "bench/bench_report.h"
#include "bench/bench_run.h"
#include "bench/bench_table.h"
#include "bench/progress.h"
#include "cli/commands.h"
#include "cli/option_lists.h"
#include "cli/render_options.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/files.h"
#include "core/image_io.h"
#include "core/inside.h"
#include "core/shards.h"
#include "core/suggest.h"
#include "render/scene_renderer.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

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
    std::optional<std::string> scenes, modes, tessellations, lights, backends, precisions, sizes,
        markdown, budgets;
    std::optional<int> frames, repeats, samples;
    std::optional<double> shininess;
    std::optional<std::string> from;
    std::optional<std::string> shard, durations, exactDir;
    bool merge = false;
    std::vector<std::string> shards; // --merge's
    std::string chartFormat = "png,svg";
    bool outGiven = false;
    bool noProgress = false;

    bench::BenchConfig config() const {
        bench::BenchConfig c = quick ? bench::quickConfig() : bench::fullConfig();
        if (scenes) setScenes(c);
        if (tessellations) setTessellations(c);
        if (lights) setLights(c);
        if (modes) setModes(c);
        if (budgets) setBudgets(c);
        if (backends) setBackends(c);
        if (precisions) setPrecisions(c);
        if (sizes) setSizes(c);
        setCountsAndShininess(c);
        bench::checkMatrixSize(c, "bench");
        return c;
    }

    // Ascending, each once.
    static void sortUnique(std::vector<int>& values) {
        std::sort(values.begin(), values.end());
        values.erase(std::unique(values.begin(), values.end()), values.end());
    }

    void setScenes(bench::BenchConfig& c) const {
        c.scenes.clear();
        // A scene named twice is measured once (its groups would be run twice).
        for (const std::string& name : splitList(*scenes))
            if (std::none_of(c.scenes.begin(), c.scenes.end(),
                             [&](const bench::BenchScene& s) { return s.name == name; }))
                c.scenes.push_back(bench::benchScene(name));
        if (c.scenes.empty()) throw Error("--scenes '{}': name at least one scene", *scenes);
    }

    void setTessellations(bench::BenchConfig& c) const {
        std::vector<int> ladder;
        for (const std::string& t : splitList(*tessellations))
            ladder.push_back(parsePositive("--tessellations", t, 4096));
        if (ladder.empty()) throw Error("--tessellations '{}': name at least one", *tessellations);
        sortUnique(ladder); // coarse to fine, each once
        for (bench::BenchScene& scene : c.scenes) {
            refuseTessellations(scene, ladder);
            scene.tessellations = ladder;
        }
    }

    // Each scene's surface has its own range of tessellations.
    static void refuseTessellations(const bench::BenchScene& scene,
                                    const std::vector<int>& ladder) {
        const int minimum = scene.kind == AnalyticSurface::Kind::Plane    ? 1
                            : scene.kind == AnalyticSurface::Kind::Teapot ? 2
                                                                          : 4;
        for (int t : ladder)
            if (t < minimum || (scene.kind == AnalyticSurface::Kind::Teapot && t > 512))
                throw Error("--tessellations {}: out of range for the {}", t, scene.name);
    }

    void setLights(bench::BenchConfig& c) const {
        std::vector<int> counts;
        for (const std::string& n : splitList(*lights))
            counts.push_back(parsePositive("--lights", n, 16));
        if (counts.empty()) throw Error("--lights '{}': name at least one light count", *lights);
        sortUnique(counts);
        for (bench::BenchScene& scene : c.scenes)
            scene.lightCounts = counts;
    }

    // --modes, with auto among them or not: the budgets auto is measured at (2 unless
    // --budgets), none without auto.
    void setModes(bench::BenchConfig& c) const {
        c.modes.clear();
        bool autoMode = false;
        for (const std::string& m : splitList(*modes)) {
            if (m == "auto")
                autoMode = true;
            else
                c.modes.push_back(bench::parseMode(m, "--modes"));
        }
        if (c.modes.empty() && !autoMode)
            throw Error("--modes '{}': name at least one mode", *modes);
        if (!autoMode) {
            if (budgets) throw Error("--budgets {}: --modes '{}' has no auto", *budgets, *modes);
            c.budgets.clear();
        } else if (c.budgets.empty()) {
            c.budgets = {2};
        }
    }

    void setBudgets(bench::BenchConfig& c) const {
        c.budgets.clear();
        for (const std::string& e : splitList(*budgets))
            c.budgets.push_back(parsePositive("--budgets", e, 255));
        if (c.budgets.empty()) throw Error("--budgets '{}': name at least one budget", *budgets);
        sortUnique(c.budgets);
    }

    void setBackends(bench::BenchConfig& c) const {
        c.backends.clear();
        for (const std::string& b : splitList(*backends))
            c.backends.push_back(bench::parseBackend(b, "--backends"));
        if (c.backends.empty())
            throw Error("--backends '{}': name at least one backend", *backends);
        // A group's cells interleave their rounds, so all its renderers live at once, and Mesa
        // gives a process two EGL displays, one driver each (render::GpuContexts).
        std::set<BackendKind> egl;
        for (BackendKind backend : c.backends)
            if (render::isEgl(backend)) egl.insert(backend);
        if (egl.size() > render::GpuContexts::kMaxEglDrivers)
            throw Error("--backends '{}': at most two of egl, egl:llvmpipe, egl:softpipe and "
                        "egl:zink in one run (Mesa sets one driver per EGL display, and a process "
                        "has two); measure the others in a second run",
                        *backends);
    }

    void setPrecisions(bench::BenchConfig& c) const {
        c.precisions.clear();
        for (const std::string& p : splitList(*precisions))
            c.precisions.push_back(bench::parsePrecision(p, "--precisions"));
        if (c.precisions.empty()) throw Error("--precisions '{}': name at least one", *precisions);
    }

    // --sizes: every scene's, in place of the sizes a scene has of its own.
    void setSizes(bench::BenchConfig& c) const {
        c.sizes.clear();
        for (const std::string& s : splitList(*sizes))
            c.sizes.push_back(bench::parseSize(s, "--sizes"));
        if (c.sizes.empty()) throw Error("--sizes '{}': name at least one size", *sizes);
        for (bench::BenchScene& scene : c.scenes)
            scene.sizes.clear();
    }

    // --frames, --repeats, --samples and --shininess.
    void setCountsAndShininess(bench::BenchConfig& c) const {
        if (frames) c.frames = parsePositive("--frames", std::to_string(*frames), 100000);
        if (repeats) c.repeats = parsePositive("--repeats", std::to_string(*repeats), 1000);
        if (samples) c.exactSamples = parsePositive("--samples", std::to_string(*samples), 64);
        if (shininess) {
            if (!(std::isfinite(*shininess) && *shininess >= 0.0))
                throw Error("--shininess {}: must be a finite number >= 0", *shininess);
            c.shininess = static_cast<float>(*shininess);
        }
    }

    // --chart-format: png, svg or both (comma-separated).
    bench::ChartFormats chartFormats() const {
        bench::ChartFormats formats{.png = false, .svg = false};
        for (const std::string& name : splitList(chartFormat)) {
            if (const std::string refusal = notOneOf(name, {"png", "svg"}); !refusal.empty())
                throw Error("--chart-format: {}", refusal);
            (name == "png" ? formats.png : formats.svg) = true;
        }
        if (!formats.png && !formats.svg)
            throw Error("--chart-format '{}': name png, svg or both", chartFormat);
        return formats;
    }

    static void prepareFolder(const char* option, const std::string& folder) {
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec || !fs::is_directory(folder))
            throw Error("{} {}: cannot create the folder{}", option, folder,
                        ec ? ": " + ec.message() : "");
        if (::access(folder.c_str(), W_OK) != 0)
            throw Error("{} {}: the folder is not writable", option, folder);
    }
    static void prepareOut(const std::string& out) { prepareFolder("--out", out); }

    // --from and --merge measure nothing: an option of the measuring is a mistake.
    void refuseMeasuring(const char* mode) const {
        const std::pair<const char*, bool> measuring[] = {{"--quick", quick},
                                                          {"--scenes", bool(scenes)},
                                                          {"--modes", bool(modes)},
                                                          {"--budgets", bool(budgets)},
                                                          {"--tessellations", bool(tessellations)},
                                                          {"--lights", bool(lights)},
                                                          {"--backends", bool(backends)},
                                                          {"--precisions", bool(precisions)},
                                                          {"--sizes", bool(sizes)},
                                                          {"--frames", bool(frames)},
                                                          {"--repeats", bool(repeats)},
                                                          {"--samples", bool(samples)},
                                                          {"--shininess", bool(shininess)},
                                                          {"--shard", bool(shard)},
                                                          {"--durations", bool(durations)},
                                                          {"--exact-dir", bool(exactDir)}};
        for (const auto& [option, given] : measuring)
            if (given)
                throw Error("{}: cannot be combined with {} (the matrix is the file's)", mode,
                            option);
    }

    // What a run or a merge writes into `dir`: the table, the charts and the report (not for
    // one shard of several: a part of the matrix), the exact images, all landing together.
    void write(const bench::BenchResults& results, const fs::path& dir, bench::ChartFormats formats,
               FileSet& files) const {
        files.stageInside(dir, "bench.csv", bench::csvText(results));
        files.stageInside(dir, "bench.json", bench::jsonDocument(results).dump(1) + "\n");
        if (results.isPartial()) return;
        const bench::Figures figures = bench::drawFigures(results, formats);
        for (const auto& [name, bytes] : figures.files)
            files.stageInside(dir, name, bytes);
        if (markdown)
            files.stage(*markdown,
                        bench::markdownReport(results, dir, fs::path(*markdown), formats));
    }

    static fs::path exactPngName(const bench::ExactImage& exact) {
        return fs::path("exact") /
               (bench::exactImageStem(exact.scene, exact.size, exact.lights) + ".png");
    }

    // --merge: the shards as one result, its charts and report; the shards' exact images copied.
    int mergeShards(bench::ChartFormats formats) const {
        refuseMeasuring("--merge");
        if (from)
            throw Error("--merge: cannot be combined with --from (merge, then --from the merged "
                        "bench.json)");
        std::vector<fs::path> paths(shards.begin(), shards.end()), folders;
        bench::BenchResults results = bench::mergeShards(paths, &folders);
        // The contact sheet again, from what the shards kept: their renders of its cells and
        // the exact images' colours (its heat maps), each from a shard that used it. Each is
        // read inside its shard's folder, no link followed (a shard is a stranger's artifact).
        constexpr std::uintmax_t kMaxPngBytes = std::uintmax_t{1} << 28;
        std::vector<std::pair<fs::path, std::vector<std::uint8_t>>>
            exactPngs; // where in --out, the bytes
        for (bench::ExactImage& exact : results.exactImages)
            for (const fs::path& folder : folders) {
                const std::string name = exactPngName(exact).string();
                auto bytes = readFileInsideIfThere(folder, name, kMaxPngBytes,
                                                   "--merge " + (folder / name).string());
                if (!bytes) continue;
                exact.result.color = decodeImage(*bytes, (folder / name).string());
                exactPngs.emplace_back(name, std::move(*bytes));
                break;
            }
        for (std::size_t i = 0; i < results.rows.size(); ++i) {
            const bench::BenchRow& row = results.rows[i];
            if (!bench::keepsImage(results.config, row.cell)) continue;
            const fs::path& folder = folders[row.shard];
            const std::string name = bench::keptImagePath(row.cell);
            if (auto bytes = readFileInsideIfThere(folder, name, kMaxPngBytes,
                                                   "--merge " + (folder / name).string()))
                results.images[i] = decodeImage(*bytes, (folder / name).string());
        }
        prepareOut(out);
        const fs::path dir(out);
        FileSet files;
        write(results, dir, formats, files);
        for (const auto& [name, bytes] : exactPngs)
            files.stageInside(dir, name, bytes);
        files.commit();
        std::cout << fmt::format("{} shards, {} cells: wrote {} (bench.csv, bench.json, the "
                                 "charts{}, {} exact images){}\n",
                                 results.shards.size(), results.rows.size(), dir.string(),
                                 results.images.empty() ? "" : ", the contact sheet",
                                 exactPngs.size(), markdown ? " and " + *markdown : std::string());
        return kExitOk;
    }

    // --from: the charts and the report again from an earlier run's bench.json, nothing
    // measured. The contact sheet and the exact images need the renders, which the JSON does
    // not hold: they stay as they are.
    int redraw(bench::ChartFormats formats) const {
        refuseMeasuring("--from");
        const bench::BenchResults results = bench::readBenchJson(*from, "--from " + *from);
        if (results.rows.empty()) throw Error("--from {}: the file has no rows", *from);
        if (results.isPartial())
            throw Error("--from {}: is shard {} of a matrix, a part the report cannot read: merge "
                        "the shards first "
                        "(shadelab bench --merge SHARD... --out DIR)",
                        *from, results.shards.front().shard.text());
        // By default next to the file, where its pictures are.
        fs::path dir = outGiven ? fs::path(out) : fs::path(*from).parent_path();
        if (dir.empty()) dir = ".";
        prepareOut(dir.string());
        const bench::Figures figures = bench::drawFigures(results, formats);
        FileSet files; // the charts and the report land together or not at all
        for (const auto& [name, bytes] : figures.files)
            files.stageInside(dir, name, bytes);
        if (markdown)
            files.stage(*markdown,
                        bench::markdownReport(results, dir, fs::path(*markdown), formats));
        files.commit();
        std::cout << fmt::format("{} cells from {}: redrew", results.rows.size(), *from);
        for (std::size_t i = 0; i < figures.files.size(); ++i)
            std::cout << (i ? ", " : " ") << (dir / figures.files[i].first).string();
        std::cout << (markdown ? " and " + *markdown : std::string()) << '\n';
        std::cerr << "shadelab bench --from: the contact sheet and exact/ need the renders, which "
                     "bench.json "
                     "does not hold: not redrawn\n";
        return kExitOk;
    }

    // --shard, --durations and --exact-dir: which groups this run measures, where the exact images
    // are.
    bench::BenchPlan plan() const {
        bench::BenchPlan plan;
        if (shard) plan.shard = parseShard(*shard, "--shard");
        if (durations) {
            if (!shard)
                throw Error("--durations {}: cuts shards; give --shard K/N too", *durations);
            const bench::BenchResults earlier =
                bench::readBenchJson(*durations, "--durations " + *durations);
            std::map<std::string, double> seconds;
            for (const bench::ShardRecord& record : earlier.shards)
                for (std::size_t g = 0; g < record.groups.size() && g < record.groupSeconds.size();
                     ++g)
                    if (std::isfinite(record.groupSeconds[g]))
                        seconds[record.groups[g].text()] = record.groupSeconds[g];
            if (seconds.empty())
                throw Error("--durations {}: holds no group times (written before `bench --shard`)",
                            *durations);
            plan.groupSeconds = std::move(seconds);
        }
        if (exactDir) {
            prepareFolder("--exact-dir", *exactDir);
            plan.exactDir = *exactDir;
        }
        return plan;
    }

    int run() const {
        if (markdown && fs::path(*markdown).extension() != ".md")
            throw Error("--markdown {}: the report must be a .md file", *markdown);
        const bench::ChartFormats formats =
            chartFormats(); // refused before anything is read or run
        if (!merge && !shards.empty())
            throw Error(
                "{}: a shard to merge, without --merge (shadelab bench --merge SHARD... --out DIR)",
                shards.front());
        if (merge) return mergeShards(formats);
        if (from) return redraw(formats);
        return measure(formats);
    }

    // The run itself: the matrix (or the shard's part of it) measured and written.
    int measure(bench::ChartFormats formats) const {
        const bench::BenchConfig c = config();
        bench::BenchPlan p = plan();
        if (p.shard.count > 1 && markdown)
            throw Error("--markdown {}: shard {} measures a part of the matrix; the report comes "
                        "from the merge "
                        "(shadelab bench --merge SHARD... --markdown FILE)",
                        *markdown, p.shard.text());
        // What can fail is tried before the long run: the shared exact images, the output
        // folder, every GPU backend.
        p.sharedExact = bench::readSharedExactImages(c, p);
        prepareOut(out);
        probeGpuBackends(c);
        announce(c, p);
        const bench::BenchResults results = runWithProgress(c, p);
        const std::size_t written = writeResults(results, formats);
        printWritten(results, p, written);
        return kExitOk;
    }

    static void probeGpuBackends(const bench::BenchConfig& c) {
        render::GpuContexts probe; // started and stopped: the run starts its own
        for (BackendKind backend : c.backends)
            if (render::isGpu(backend)) probe.get(backend);
    }

    // What is about to be measured, and where it goes.
    void announce(const bench::BenchConfig& c, const bench::BenchPlan& p) const {
        const std::vector<bench::BenchGroup> groups = bench::benchGroups(c);
        const std::size_t shardGroups = bench::groupsOfShard(groups, p).size();
        std::cerr << fmt::format("shadelab bench: {} cells, {} round(s) each, into {}{}\n",
                                 bench::expandMatrix(c).size(), c.repeats, fs::path(out).string(),
                                 p.shard.count > 1
                                     ? fmt::format(" (shard {}: {} of the {} groups)",
                                                   p.shard.text(), shardGroups, groups.size())
                                     : "");
    }

    bench::BenchResults runWithProgress(const bench::BenchConfig& c,
                                        const bench::BenchPlan& p) const {
        bench::ProgressBar bar(!noProgress);
        bench::BenchResults results =
            bench::runBench(c, p, [&](int done, int total, const std::string& label) {
                bar.update(done, total, label);
            });
        bar.finish();
        return results;
    }

    // Everything is computed before anything is written; each file lands whole. Returns how
    // many files were written.
    std::size_t writeResults(const bench::BenchResults& results,
                             bench::ChartFormats formats) const {
        const fs::path dir(out);
        // The results, their pictures and the report land together or not at all.
        FileSet files;
        write(results, dir, formats, files);
        for (const bench::ExactImage& exact : results.exactImages) {
            const fs::path name = exactPngName(exact);
            files.stageInside(dir, name, encodePng(exact.result.color, (dir / name).string()));
        }
        // A shard keeps the renders of the contact sheet's cells, for the merge to draw it.
        if (results.isPartial())
            for (const auto& [index, image] : results.images) {
                const std::string name = bench::keptImagePath(results.rows[index].cell);
                files.stageInside(dir, name, encodePng(image, (dir / name).string()));
            }
        const std::size_t written = files.size();
        files.commit();
        return written;
    }

    void printWritten(const bench::BenchResults& results, const bench::BenchPlan& p,
                      std::size_t written) const {
        const fs::path dir(out);
        std::cout << fmt::format("{} cells in {:.0f} s: wrote {} files into {}{}",
                                 results.rows.size(), results.totalSeconds, written, dir.string(),
                                 markdown ? " and " + *markdown : std::string());
        if (results.isPartial())
            std::cout << fmt::format("; shard {}: the charts and the report come from the merge "
                                     "(shadelab bench --merge)",
                                     p.shard.text());
        std::cout << '\n';
    }
};

// --quick, and where the results go.
void addRunOptions(CLI::App* sub, BenchCommand& command) {
    sub->add_flag(
        "--quick", command.quick,
        "a small matrix: the sphere, the textured plane, the flat facet and the sphere with 1 "
        "and 4 lights, on egl and cpu, at 320x240 (docs/usage.md: about 20 s)");
    sub->add_option("--out", command.out,
                    "folder for bench.csv, bench.json, the PNGs, and exact/ (the exact images)")
        ->type_name("DIR")
        ->capture_default_str();
    sub->add_option("--markdown", command.markdown,
                    "also write a Markdown report (docs/trade.md) linking the PNGs in --out")
        ->type_name("FILE");
}

// The matrix: the scenes, modes, budgets, tessellations, lights, backends, precisions and sizes,
// and how each cell is measured.
void addMatrixOptions(CLI::App* sub, BenchCommand& command) {
    sub->add_option(
        "--scenes", command.scenes,
        "comma-separated: sphere, torus, plane, teapot, facet (flat's exact case), lights "
        "(the sphere with 1, 2, 4 and 8 lights), sphere-file, torus-file, teapot-file (the "
        "mesh as a file gives it: no procedural layout)");
    sub->add_option("--modes", command.modes,
                    "comma-separated: flat, gouraud, phong, auto (--mode auto at each of "
                    "--budgets; default: all)");
    sub->add_option(
        "--budgets", command.budgets,
        "comma-separated error budgets E (1 to 255 steps) of the auto cells (default 1,2,4,8; "
        "--quick: 2)");
    sub->add_option("--tessellations", command.tessellations,
                    "comma-separated, for every scene (default: each scene's own ladder)");
    sub->add_option("--lights", command.lights,
                    "comma-separated light counts (1 to 16) for every scene (default: 1; the "
                    "lights scene 1,2,4,8)");
    sub->add_option("--backends", command.backends,
                    "comma-separated: egl, egl:llvmpipe, egl:softpipe, egl:zink, osmesa, cpu");
    sub->add_option("--precisions", command.precisions, "comma-separated: highp, mediump");
    sub->add_option("--sizes", command.sizes, "comma-separated WxH list");
    sub->add_option("--frames", command.frames, "timed GPU frames per cell and round");
    sub->add_option("--repeats", command.repeats, "rounds over the cells");
    sub->add_option("--samples", command.samples, "the exact image's N x N samples per pixel");
    sub->add_option("--shininess", command.shininess, "Phong exponent of every scene (default 32)");
}

// Redrawing an earlier run, the charts' format and the progress bar.
void addOutputOptions(CLI::App* sub, BenchCommand& command) {
    sub->add_option("--from", command.from,
                    "redraw the charts (and --markdown's report) from an earlier run's bench.json, "
                    "measuring nothing; --out defaults to the file's folder")
        ->type_name("FILE");
    sub->add_option("--chart-format", command.chartFormat,
                    "png, svg or png,svg: the charts' files (the contact sheet is a PNG in either)")
        ->capture_default_str();
    sub->add_flag("--no-progress", command.noProgress, "no progress bar even on a terminal");
}

// Shards: one of N measured, the exact images they share, and their merge.
void addShardOptions(CLI::App* sub, BenchCommand& command) {
    sub->add_option(
           "--shard", command.shard,
           "measure only shard K of N (1-based): whole groups (a scene at a tessellation, every "
           "size), every "
           "Nth of them shuffled with a fixed seed, from the Kth; merge the shards with --merge")
        ->type_name("K/N");
    sub->add_option("--durations", command.durations,
                    "with --shard: cut the shards by an earlier run's bench.json, costliest groups "
                    "first to the least "
                    "loaded shard")
        ->type_name("FILE");
    sub->add_option("--exact-dir", command.exactDir,
                    "a folder of exact images shared by the shards: each read from it where there, "
                    "else computed and "
                    "written to it")
        ->type_name("DIR");
    sub->add_flag("--merge", command.merge,
                  "merge the shards named (their --out folders or bench.json files) into --out, "
                  "with the charts and "
                  "--markdown's report; measures nothing");
    sub->add_option("SHARD", command.shards, "with --merge: a shard's --out folder or bench.json")
        ->type_name("DIR")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

} // namespace

Command addBenchCommand(CLI::App& app) {
    auto command = std::make_shared<BenchCommand>();
    CLI::App* sub = app.add_subcommand(
        "bench", "measure the speed-for-accuracy trade: time and error against the exact image of "
                 "every mode x tessellation x backend x precision x size");
    addRunOptions(sub, *command);
    addMatrixOptions(sub, *command);
    addOutputOptions(sub, *command);
    addShardOptions(sub, *command);
    CLI::Option* outOption = sub->get_option("--out");
    return [command, sub, outOption]() {
        if (!sub->parsed()) return -1;
        command->outGiven = outOption->count() > 0;
        return command->run();
    };
}

} // namespace shadelab::cli
