#include "choice/cost_file.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "core/json_read.h"

namespace shadelab::choice {
namespace {

constexpr const char* kFormat = "shadelab-cost-model";
constexpr std::int64_t kFormatVersion = 1;
constexpr std::uintmax_t kMaxFileBytes = 1u << 20;

// render::backendNames() less exact (choice lies below render: the names are repeated here,
// and tests/unit/cost_model_test.cpp holds them to render's).
bool isKnownBackend(std::string_view name) {
    for (std::string_view known : kCalibratedBackends)
        if (name == known) return true;
    return false;
}

} // namespace

int rasteriserThreads(std::string_view backend) {
    const int cpus = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (backend == "cpu") return cpus;
    if (backend == "egl:softpipe") return 1; // softpipe rasterises on the calling thread
    if (const char* set = std::getenv("LP_NUM_THREADS"); set && *set) {
        char* end = nullptr;
        const long n = std::strtol(set, &end, 10);
        if (end && *end == '\0' && n >= 0 && n <= 1024) return static_cast<int>(n);
    }
    return std::min(cpus, 16);
}

std::string cpuDriverDescription() { return "shadelab CPU reference"; }

std::filesystem::path costFilePath() {
    if (const char* named = std::getenv("SHADELAB_COST_MODEL"); named && *named) return named;
    if (const char* config = std::getenv("XDG_CONFIG_HOME"); config && *config && config[0] == '/')
        return std::filesystem::path(config) / "shadelab" / "cost-model.json";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::filesystem::path(home) / ".config" / "shadelab" / "cost-model.json";
    return {};
}

std::vector<FittedModel> readCostFile(const std::filesystem::path& path) {
    const std::string where = path.string();
    const std::vector<std::uint8_t> bytes = readRegularFile(path, kMaxFileBytes, where);
    const nlohmann::json document = parseStrangerJson(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), 8, where);
    if (!document.is_object()) throw Error("{}: not a cost model (a JSON object expected)", where);
    if (jsonString(document, "format", where, 64) != kFormat)
        throw Error("{}: not a cost model (format is not \"{}\")", where, kFormat);
    const std::int64_t version = jsonInteger(document, "version", where, 0, 1000);
    if (version != kFormatVersion)
        throw Error("{}: cost model format version {}, this shadelab reads {}", where, version,
                    kFormatVersion);
    const nlohmann::json& models = jsonArray(document, "models", where, 16);
    std::vector<FittedModel> out;
    for (std::size_t i = 0; i < models.size(); ++i) {
        const std::string at = fmt::format("{}: models[{}]", where, i);
        const nlohmann::json& m = models[i];
        if (!m.is_object()) throw Error("{}: an object expected", at);
        FittedModel f;
        f.backend = jsonString(m, "backend", at, 16);
        if (!isKnownBackend(f.backend))
            throw Error("{}: unknown backend '{}' (egl, egl:llvmpipe, egl:softpipe, egl:zink, "
                        "osmesa, cpu)",
                        at, f.backend);
        for (const FittedModel& earlier : out)
            if (earlier.backend == f.backend)
                throw Error("{}: a second model for {}", at, f.backend);
        f.driver = jsonString(m, "driver", at, 1024);
        f.threads = static_cast<int>(jsonInteger(m, "threads", at, 0, 1024));
        f.machine = jsonString(m, "machine", at, 1024);
        f.date = jsonString(m, "date", at, 64);
        f.version = jsonString(m, "shadelab_version", at, 64);
        const nlohmann::json& fit = jsonObject(m, "fit", at);
        f.cells = static_cast<std::size_t>(jsonInteger(fit, "cells", at + ": fit", 0, 1'000'000));
        f.medianRelativeError = jsonNumber(fit, "median_relative_error", at + ": fit", 0.0, 1e9);
        f.largestRelativeError = jsonNumber(fit, "largest_relative_error", at + ": fit", 0.0, 1e9);
        const nlohmann::json& terms = jsonObject(m, "ms", at);
        if (terms.size() != kCostTerms)
            throw Error("{}: ms has {} terms, a cost model has {}", at, terms.size(), kCostTerms);
        for (std::size_t t = 0; t < kCostTerms; ++t) {
            const std::string name(termName(t));
            f.model.ms[t] = jsonNumber(terms, name.c_str(), at + ": ms", 0.0, 1e6);
        }
        out.push_back(std::move(f));
    }
    return out;
}

std::string costFileText(const std::vector<FittedModel>& models) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const FittedModel& f : models) {
        nlohmann::ordered_json terms = nlohmann::ordered_json::object();
        for (std::size_t t = 0; t < kCostTerms; ++t)
            terms[std::string(termName(t))] = f.model.ms[t];
        list.push_back({{"backend", f.backend},
                        {"driver", f.driver},
                        {"threads", f.threads},
                        {"machine", f.machine},
                        {"date", f.date},
                        {"shadelab_version", f.version},
                        {"fit",
                         {{"cells", f.cells},
                          {"median_relative_error", f.medianRelativeError},
                          {"largest_relative_error", f.largestRelativeError}}},
                        {"ms", terms}});
    }
    nlohmann::ordered_json document{
        {"format", kFormat}, {"version", kFormatVersion}, {"models", list}};
    return document.dump(2) + "\n";
}

ChosenCostModel chooseCostModel(std::string_view backend, std::string_view driver) {
    ChosenCostModel chosen{costModelShipped(backend), "shipped", ""};
    const std::filesystem::path path = costFilePath();
    if (path.empty()) return chosen;
    std::error_code error;
    // No file where none was named: the shipped model, quietly. A file named by
    // SHADELAB_COST_MODEL must be there.
    const bool named = std::getenv("SHADELAB_COST_MODEL") && *std::getenv("SHADELAB_COST_MODEL");
    if (!named && !std::filesystem::exists(std::filesystem::symlink_status(path, error)))
        return chosen;
    std::vector<FittedModel> models;
    try {
        models = readCostFile(path);
    } catch (const Error& e) {
        chosen.warning = fmt::format(
            "{}; the shipped cost model decides (shadelab calibrate writes a new one)", e.what());
        return chosen;
    }
    const int threads = rasteriserThreads(backend);
    for (const FittedModel& f : models) {
        if (f.backend != backend) continue;
        if (f.driver != driver || f.threads != threads) {
            chosen.warning =
                fmt::format("{}: its {} model was fitted on '{}' with {} rasteriser threads, this "
                            "is '{}' with {}; the shipped "
                            "cost model decides (run shadelab calibrate on this machine)",
                            path.string(), backend, f.driver, f.threads, driver, threads);
            return chosen;
        }
        chosen.model = f.model;
        chosen.source = fmt::format("calibrated: {} ({})", path.string(), f.date);
        return chosen;
    }
    return chosen; // calibrated for other backends only
}

const ChosenCostModel& costModelFor(std::string_view backend, std::string_view driver) {
    static std::mutex mutex;
    static std::map<std::tuple<std::string, std::string, std::string>, ChosenCostModel> chosen;
    const std::lock_guard lock(mutex);
    const auto key =
        std::make_tuple(std::string(backend), std::string(driver), costFilePath().string());
    auto it = chosen.find(key);
    if (it == chosen.end()) {
        it = chosen.emplace(key, chooseCostModel(backend, driver)).first;
        if (!it->second.warning.empty())
            std::cerr << "shadelab: warning: " << it->second.warning << "\n";
    }
    return it->second;
}

} // namespace shadelab::choice
