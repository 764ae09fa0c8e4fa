#pragma once
// The cost model's terms (choice/cost_model.h) fitted to measured frames: the coefficients,
// each >= 0, that minimise the squared relative error of the predicted frame times (frames
// span 0.3 to 300 ms, and each should count alike), by Lawson and Hanson's non-negative least
// squares. A term no sample exercises is 0. Used by `shadelab calibrate` (bench/calibrate.h).
#include <string>
#include <utility>
#include <vector>

#include "choice/cost_model.h"

namespace shadelab::bench {

struct FitSample {
    choice::CostTerms counts{}; // the frame's term counts (choice::termCounts)
    double ms = 0.0;            // its measured median frame, > 0
};

struct FitQuality {
    std::size_t cells = 0;
    double medianRelativeError = 0.0; // |fit - measured| / measured
    double largestRelativeError = 0.0;
};
FitQuality fitQuality(const std::vector<double>& predictedMs,
                      const std::vector<double>& measuredMs);

// Throws Error when there are no samples or a sample's time is not positive.
choice::CostModel fitCostTerms(const std::vector<FitSample>& samples);

// The slope of the least-squares line (with an intercept) through (x, y) points, e.g. a frame
// time over the light count; 0 when there is no spread in x.
inline double leastSquaresSlope(const std::vector<std::pair<double, double>>& points) {
    double meanX = 0, meanY = 0;
    for (const auto& [x, y] : points)
        meanX += x, meanY += y;
    meanX /= static_cast<double>(points.size());
    meanY /= static_cast<double>(points.size());
    double sxy = 0, sxx = 0;
    for (const auto& [x, y] : points) {
        const double dx = x - meanX;
        sxy += dx * (y - meanY);
        sxx += dx * dx;
    }
    return sxx > 0 ? sxy / sxx : 0.0;
}

} // namespace shadelab::bench
