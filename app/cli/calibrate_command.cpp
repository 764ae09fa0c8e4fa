// shadelab calibrate: the cost model of `--mode auto` fitted on this machine (app/bench/
// calibrate.h, docs/auto.md "The cost model"). Times the calibration's cells on each backend,
// fits the terms, prints what each costs and how well the fit describes its cells, and writes
// the file render, compare, view and bench read (choice/cost_file.h).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench/calibrate.h"
#include "bench/progress.h"
#include "choice/cost_file.h"
#include "cli/commands.h"
#include "cli/option_lists.h"
#include "core/atomic_write.h"
#include "core/build_info.h"
#include "core/error.h"
#include "core/process_info.h"
#include "core/text.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

struct CalibrateCommand {
    std::string backends = "egl,osmesa";
    std::string out;
    bool json = false;
    bool quick = false;
    bool noProgress = false;
};

std::vector<render::BackendKind> parseBackends(const std::string& text) {
    std::vector<render::BackendKind> out;
    for (const std::string& item : splitList(text)) {
        const render::BackendKind kind = render::parseBackendName(item, "--backends");
        if (kind == render::BackendKind::Exact)
            throw Error(
                "--backends: the exact backend draws no triangles, it has no cost to calibrate");
        bool seen = false;
        for (render::BackendKind k : out)
            seen = seen || k == kind;
        if (!seen) out.push_back(kind);
    }
    if (out.empty())
        throw Error("--backends '{}': name at least one backend (egl, egl:DRIVER, osmesa, cpu)",
                    text);
    return out;
}

// The share of the cells' measured time each term's fitted part makes up: which terms matter.
std::vector<double> termShares(const bench::BackendCalibration& c) {
    std::vector<double> share(choice::kCostTerms, 0.0);
    double total = 0.0;
    for (const bench::CalibrationCell& cell : c.cells) {
        for (std::size_t t = 0; t < choice::kCostTerms; ++t)
            share[t] += c.model.ms[t] * cell.counts[t];
        total += cell.fittedMs;
    }
    for (double& s : share)
        s = total > 0.0 ? s / total : 0.0;
    return share;
}

const bench::CalibrationCell* findCell(const bench::BackendCalibration& c,
                                       const std::string& label) {
    for (const bench::CalibrationCell& cell : c.cells)
        if (cell.label == label) return &cell;
    return nullptr;
}

void printCalibration(const bench::BackendCalibration& c, std::ostream& out) {
    const std::string backend = render::toString(c.backend);
    out << fmt::format("{}: {}, {} rasteriser threads, {}\n", backend, c.driver, c.threads,
                       c.machine);
    out << fmt::format(
        "  {} cells measured in {:.1f} s; the fit is off a median {:.1f}% of a cell's frame, at "
        "most {:.1f}%\n",
        c.cells.size(), c.seconds, 100.0 * c.quality.medianRelativeError,
        100.0 * c.quality.largestRelativeError);
    const std::vector<double> share = termShares(c);
    out << fmt::format("  {:<22} {:>14}  {:<24} {:>7}\n", "term", "cost", "per", "share");
    for (std::size_t t = 0; t < choice::kCostTerms; ++t) {
        const double ms = c.model.ms[t];
        const std::string cost = ms == 0.0    ? "0"
                                 : ms >= 0.1  ? fmt::format("{:.3f} ms", ms)
                                 : ms >= 1e-4 ? fmt::format("{:.3f} us", ms * 1e3)
                                              : fmt::format("{:.3f} ns", ms * 1e6);
        std::string per(choice::termUnit(t));
        if (per.rfind("ms ", 0) == 0) per = per.substr(3);
        out << fmt::format("  {:<22} {:>14}  {:<24} {:>6.1f}%\n", choice::termName(t), cost, per,
                           100.0 * share[t]);
    }
    // A sliver against a compact triangle of the same area: the same plane in as many
    // triangles, as a square grid and as strips the image's height.
    for (const char* size : {"640x480", "1920x1080"})
        for (const auto& [strips, side] :
             {std::pair{4096, 64}, std::pair{1024, 32}, std::pair{256, 16}})
            for (ShadingMode mode : kAllShadingModes) {
                const auto* compact =
                    findCell(c, fmt::format("grid {}x{} {} {}", side, side, size, toString(mode)));
                const auto* sliver =
                    findCell(c, fmt::format("grid {}x1 {} {}", strips, size, toString(mode)));
                if (!compact || !sliver) continue;
                out << fmt::format("  {:>9} {:<7} {:>5} triangles as strips {:7.2f} ms, as a "
                                   "square grid {:7.2f} ms: "
                                   "{:5.2f}x (the model: {:5.2f}x)\n",
                                   size, toString(mode), 2 * strips, sliver->measuredMs,
                                   compact->measuredMs, sliver->measuredMs / compact->measuredMs,
                                   sliver->fittedMs / compact->fittedMs);
            }
}

nlohmann::ordered_json calibrationJson(const bench::BackendCalibration& c) {
    nlohmann::ordered_json terms = nlohmann::ordered_json::object();
    for (std::size_t t = 0; t < choice::kCostTerms; ++t)
        terms[std::string(choice::termName(t))] = c.model.ms[t];
    nlohmann::ordered_json cells = nlohmann::ordered_json::array();
    for (const bench::CalibrationCell& cell : c.cells)
        cells.push_back({{"label", cell.label},
                         {"study", cell.study},
                         {"mode", toString(cell.mode)},
                         {"measured_ms", cell.measuredMs},
                         {"model_ms", cell.fittedMs}});
    return {{"backend", render::toString(c.backend)},
            {"driver", c.driver},
            {"threads", c.threads},
            {"machine", c.machine},
            {"seconds", c.seconds},
            {"median_relative_error", c.quality.medianRelativeError},
            {"largest_relative_error", c.quality.largestRelativeError},
            {"ms", terms},
            {"cells", cells}};
}

// The file to write: --out, else the one the commands read.
fs::path costFileToWrite(const CalibrateCommand& command) {
    const fs::path path = command.out.empty() ? choice::costFilePath() : fs::path(command.out);
    if (path.empty())
        throw Error("--out: no file named, and neither SHADELAB_COST_MODEL, "
                    "XDG_CONFIG_HOME nor HOME is set");
    return path;
}

// What is kept: the file's models of other backends. A broken file is refused before
// anything is measured, not overwritten.
std::vector<choice::FittedModel> modelsAlreadyIn(const fs::path& path) {
    std::vector<choice::FittedModel> kept;
    std::error_code error;
    if (fs::exists(fs::symlink_status(path, error))) {
        try {
            kept = choice::readCostFile(path);
        } catch (const Error& e) {
            throw Error("{} (not overwritten: remove it, or name another file with --out)",
                        e.what());
        }
    }
    return kept;
}

// The calibration of each backend, with a progress bar (unless --no-progress).
std::vector<bench::BackendCalibration>
measureBackends(const CalibrateCommand& command, const std::vector<render::BackendKind>& backends) {
    bench::CalibrationOptions options;
    options.backends = backends;
    options.small = command.quick;
    if (command.quick) options.msPerCell = 30.0;
    bench::ProgressBar bar(!command.noProgress);
    options.progress = [&](int done, int total, const std::string& label) {
        bar.update(done, total, label);
    };
    std::vector<bench::BackendCalibration> calibrations = bench::calibrate(options);
    bar.finish();
    return calibrations;
}

// The file's models: those kept of the backends not calibrated now, then the new fits.
std::vector<choice::FittedModel>
modelsToWrite(const std::vector<choice::FittedModel>& kept,
              const std::vector<render::BackendKind>& backends,
              const std::vector<bench::BackendCalibration>& calibrations) {
    const std::string date = utcTimestamp(std::chrono::system_clock::now());
    std::vector<choice::FittedModel> models;
    for (const choice::FittedModel& f : kept) {
        bool replaced = false;
        for (render::BackendKind b : backends)
            replaced = replaced || f.backend == render::toString(b);
        if (!replaced) models.push_back(f);
    }
    for (const bench::BackendCalibration& c : calibrations) {
        choice::FittedModel f;
        f.backend = render::toString(c.backend);
        f.driver = c.driver;
        f.threads = c.threads;
        f.machine = c.machine;
        f.date = date;
        f.version = shadelabVersion();
        f.cells = c.cells.size();
        f.medianRelativeError = c.quality.medianRelativeError;
        f.largestRelativeError = c.quality.largestRelativeError;
        f.model = c.model;
        models.push_back(std::move(f));
    }
    return models;
}

// What was measured and where it went: JSON (--json) or the table of each backend.
void printCalibrations(const CalibrateCommand& command,
                       const std::vector<bench::BackendCalibration>& calibrations,
                       const fs::path& path) {
    if (command.json) {
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (const bench::BackendCalibration& c : calibrations)
            list.push_back(calibrationJson(c));
        std::cout << nlohmann::ordered_json{{"wrote", path.string()}, {"calibrations", list}}.dump(
                         2)
                  << "\n";
    } else {
        for (const bench::BackendCalibration& c : calibrations)
            printCalibration(c, std::cout);
        std::cout << "wrote " << printable(path.string()) << "\n";
    }
}

int runCalibrate(const CalibrateCommand& command) {
    const std::vector<render::BackendKind> backends = parseBackends(command.backends);
    const fs::path path = costFileToWrite(command);
    const std::vector<choice::FittedModel> kept = modelsAlreadyIn(path);
    if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
    const std::vector<bench::BackendCalibration> calibrations = measureBackends(command, backends);
    writeFileAtomically(path, choice::costFileText(modelsToWrite(kept, backends, calibrations)));
    printCalibrations(command, calibrations, path);
    return kExitOk;
}

} // namespace

Command addCalibrateCommand(CLI::App& app) {
    auto command = std::make_shared<CalibrateCommand>();
    CLI::App* sub =
        app.add_subcommand("calibrate", "fit --mode auto's cost model to this machine: time "
                                        "calibration scenes on each backend, fit the "
                                        "cost of each term, write the file render, compare, view "
                                        "and bench read (about 50 s a backend)");
    sub->add_option("--backends", command->backends,
                    "comma-separated: egl, egl:llvmpipe, egl:softpipe, egl:zink, osmesa, cpu "
                    "(default egl,osmesa)");
    sub->add_option(
        "-o,--out", command->out,
        "the cost-model file to write (default $SHADELAB_COST_MODEL, else "
        "$XDG_CONFIG_HOME/shadelab/cost-model.json, else ~/.config/shadelab/cost-model.json)");
    sub->add_flag("--json", command->json,
                  "print the calibration (every cell, measured and fitted) as JSON on stdout");
    sub->add_flag(
        "--quick", command->quick,
        "three scenes only, in seconds: to try the command; the model it writes is rough");
    sub->add_flag("--no-progress", command->noProgress, "no progress bar even on a terminal");
    sub->footer("A model in the file is used where it was fitted for the same driver and "
                "rasteriser thread count "
                "(LP_NUM_THREADS); otherwise shadelab warns and the shipped model decides. Models "
                "of backends not "
                "calibrated now are kept.");
    return [command, sub]() {
        if (!sub->parsed()) return -1;
        try {
            return runCalibrate(*command);
        } catch (const std::exception& e) {
            std::cerr << "shadelab calibrate: " << printable(e.what()) << "\n";
            return kExitError;
        }
    };
}

} // namespace shadelab::cli
