#include "plot/axis_ticks.h"

#include <algorithm>
#include <cmath>

namespace shadelab::plot {
namespace {

double powerOfTen(int exponent) {
    // Division for negative exponents gives the correctly rounded 0.001 rather than pow's.
    return exponent >= 0 ? std::pow(10.0, exponent) : 1.0 / std::pow(10.0, -exponent);
}

double niceStep(double span, int targetCount) {
    const double raw = span / std::max(1, targetCount);
    const double magnitude = powerOfTen(static_cast<int>(std::floor(std::log10(raw))));
    const double normalised = raw / magnitude;
    const double nice = normalised < 1.5   ? 1.0
                        : normalised < 3.5 ? 2.0
                        : normalised < 7.5 ? 5.0
                                           : 10.0;
    return nice * magnitude;
}

bool nearlyIn(double value, const std::vector<double>& values) {
    return std::any_of(values.begin(), values.end(),
                       [&](double v) { return std::abs(v - value) <= 1e-9 * std::abs(v); });
}

} // namespace

std::vector<double> linearTicks(double min, double max, int targetCount) {
    if (!std::isfinite(min) || !std::isfinite(max)) return {};
    if (min > max) std::swap(min, max);
    const double span = max - min;
    if (!(span > 0.0) || !std::isfinite(span)) return {min};
    const double step = niceStep(span, targetCount);
    const double first = std::ceil(min / step - 1e-9), last = std::floor(max / step + 1e-9);
    std::vector<double> ticks;
    for (double k = first; k <= last && ticks.size() < 100; k += 1.0) {
        const double v = k * step;
        ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    }
    return ticks;
}

std::vector<double> logTicks(double min, double max) {
    if (!std::isfinite(min) || !std::isfinite(max) || !(min > 0.0) || !(max > 0.0)) return {};
    if (min > max) std::swap(min, max);
    const double decades = std::log10(max / min);
    const int first = static_cast<int>(std::floor(std::log10(min)));
    const int last = static_cast<int>(std::ceil(std::log10(max)));
    const std::vector<double> mantissas =
        decades <= 2.5 ? std::vector{1.0, 2.0, 5.0} : std::vector{1.0};
    const int every = decades <= 12.0 ? 1 : static_cast<int>(std::ceil(decades / 8.0));
    std::vector<double> ticks;
    for (int exponent = first; exponent <= last; ++exponent) {
        if (((exponent % every) + every) % every != 0) continue;
        for (double m : mantissas) {
            const double v = m * powerOfTen(exponent);
            // A relative tolerance so that 10^k computed in double still counts at the ends.
            if (v >= min * (1 - 1e-12) && v <= max * (1 + 1e-12)) ticks.push_back(v);
        }
    }
    if (ticks.size() >= 2) return ticks;
    std::vector<double> linear = linearTicks(min, max, 5);
    std::erase_if(linear, [](double v) { return !(v > 0.0); });
    return linear;
}

std::vector<double> logMinorTicks(double min, double max, const std::vector<double>& ticks) {
    std::vector<double> minor;
    const int first = static_cast<int>(std::floor(std::log10(min)));
    const int last = static_cast<int>(std::ceil(std::log10(max)));
    for (int exponent = first; exponent <= last; ++exponent)
        for (int m = 1; m <= 9; ++m) {
            const double v = m * powerOfTen(exponent);
            if (v >= min && v <= max && !nearlyIn(v, ticks)) minor.push_back(v);
        }
    return minor;
}

} // namespace shadelab::plot
