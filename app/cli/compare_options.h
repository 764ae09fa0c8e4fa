#pragma once
// The comparison options `diff` and `compare` share: idiff's thresholds, --heatmap, --json.
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "compare/image_compare.h"
#include "core/atomic_write.h"

namespace shadelab::cli {

struct CompareOptions {
    std::string fail, failPercent, hardFail, warn, warnPercent, hardWarn;
    std::optional<std::string> heatmap;
    bool json = false;
};

// `defaults` are the thresholds this command uses when an option is not given.
void addCompareOptions(CLI::App& command, CompareOptions& options,
                       const CompareThresholds& defaults);
CompareThresholds toThresholds(const CompareOptions& options);

// Prints the result (text or JSON), writes the heatmap, returns the exit code: 0 pass or
// warning, 1 failure.
// The heat map (if asked for) is staged into `outputs`, which the caller commits before it
// prints `out`: a run whose files cannot be written reports only that.
int reportComparison(const CompareResult& result, const CompareOptions& options, const Image& a,
                     const Image& b, std::optional<Rgba8> background, FileSet& outputs,
                     std::ostream& out);

} // namespace shadelab::cli
