#include "cli/compare_options.h"

#include <cmath>
#include <iostream>
#include <limits>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/image_io.h"

namespace shadelab::cli {
namespace {
// A default as a user would type it: 0.05, inf, or 1.5/255 rather than 0.0058823529411764705.
std::string text(double value) {
    if (std::isinf(value)) return "inf";
    const std::string decimal = fmt::format("{}", value);
    const double steps = value * 255.0;
    if (decimal.size() > 6 && std::abs(steps * 2.0 - std::round(steps * 2.0)) < 1e-9)
        return fmt::format("{}/255", std::round(steps * 2.0) / 2.0);
    return decimal;
}
double parseOrInfinity(const std::string& option, const std::string& value) {
    return value == "inf" ? std::numeric_limits<double>::infinity() : parseThreshold(option, value);
}
} // namespace

void addCompareOptions(CLI::App& command, CompareOptions& o, const CompareThresholds& d) {
    o.fail = text(d.fail);
    o.failPercent = text(d.failPercent);
    o.hardFail = text(d.hardFail);
    o.warn = text(d.warn);
    o.warnPercent = text(d.warnPercent);
    o.hardWarn = text(d.hardWarn);
    command
        .add_option("--fail", o.fail,
                    "a pixel fails when a channel differs by more than this "
                    "(fraction of full scale, or N/255)")
        ->capture_default_str();
    command
        .add_option("--failpercent", o.failPercent,
                    "the comparison fails when more than this "
                    "percentage of pixels fail")
        ->capture_default_str();
    command
        .add_option("--hardfail", o.hardFail, "...or when any channel differs by more than this")
        ->capture_default_str();
    command.add_option("--warn", o.warn, "warning threshold per channel")->capture_default_str();
    command.add_option("--warnpercent", o.warnPercent, "warning percentage")->capture_default_str();
    command.add_option("--hardwarn", o.hardWarn, "warn when any channel differs by more than this")
        ->capture_default_str();
    command.add_option("--heatmap", o.heatmap, "write a difference picture (PNG)")
        ->type_name("FILE");
    command.add_flag("--json", o.json, "print the result as one JSON object");
}

CompareThresholds toThresholds(const CompareOptions& o) {
    CompareThresholds t;
    t.fail = parseThreshold("--fail", o.fail);
    t.failPercent = parseThreshold("--failpercent", o.failPercent);
    t.hardFail = parseOrInfinity("--hardfail", o.hardFail);
    t.warn = parseThreshold("--warn", o.warn);
    t.warnPercent = parseThreshold("--warnpercent", o.warnPercent);
    t.hardWarn = parseOrInfinity("--hardwarn", o.hardWarn);
    return t;
}

int reportComparison(const CompareResult& result, const CompareOptions& o, const Image& a,
                     const Image& b, std::optional<Rgba8> background, FileSet& outputs,
                     std::ostream& out) {
    if (o.heatmap)
        outputs.stage(*o.heatmap, encodePng(differenceHeatmap(a, b, background), *o.heatmap));
    out << (o.json ? result.json() : result.summary());
    return result.verdict == CompareVerdict::Fail ? kExitFailed : kExitOk;
}

} // namespace shadelab::cli
