#pragma once
// Where `--mode auto` finds its cost model (docs/auto.md "The cost model"): the file `shadelab
// calibrate` writes, $SHADELAB_COST_MODEL, else $XDG_CONFIG_HOME/shadelab/cost-model.json
// (~/.config/shadelab/cost-model.json), one fitted model per backend with the machine, driver
// and rasteriser threads it was fitted on. A model fitted for another driver or thread count is
// named in a warning and not used; a broken file too. Without a usable file, the shipped model
// (choice/cost_model.h) decides.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "choice/cost_model.h"

namespace shadelab::choice {

// The backends a cost model is fitted for: render::backendNames() less exact.
inline constexpr std::string_view kCalibratedBackends[] = {
    "egl", "egl:llvmpipe", "egl:softpipe", "egl:zink", "osmesa", "cpu"};

// The threads that rasterise on a backend: llvmpipe's LP_NUM_THREADS where set, else the
// CPUs (at most 16, llvmpipe's limit in Mesa 22); the cpu reference's hardware threads.
int rasteriserThreads(std::string_view backend);
// The cpu backend's "driver": "shadelab CPU reference".
std::string cpuDriverDescription();

struct FittedModel {
    std::string backend; // one of kCalibratedBackends
    std::string driver;  // the GL strings of the context it was fitted on
    int threads = 0;     // rasteriserThreads when fitted
    std::string machine; // machineDescription()
    std::string date;    // "2026-12-23T01:30:00Z"
    std::string version; // shadelab's
    std::size_t cells = 0;
    double medianRelativeError = 0.0, largestRelativeError = 0.0; // the fit over its cells
    CostModel model;
};

std::filesystem::path costFilePath(); // "" where neither variable nor HOME is set

// Throws Error "FILE: ..." for a file that is missing, not JSON, or not a cost model (every
// value checked; a term missing or negative, an unknown backend).
std::vector<FittedModel> readCostFile(const std::filesystem::path& path);
std::string costFileText(const std::vector<FittedModel>& models);

// The model for a backend drawn by `driver`: the file's where it matches, else the shipped one.
struct ChosenCostModel {
    CostModel model;
    std::string source;  // "shipped" or "calibrated: FILE (DATE)"
    std::string warning; // why the file was not used, naming it; "" when none
};
ChosenCostModel chooseCostModel(std::string_view backend, std::string_view driver);

// chooseCostModel, read once per process for each backend, driver and file, its warning
// printed on stderr then.
const ChosenCostModel& costModelFor(std::string_view backend, std::string_view driver);

} // namespace shadelab::choice
