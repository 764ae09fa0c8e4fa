#pragma once
// The order statistics every part reports (bench's frame times, the viewer's frames, the cost
// split of shards, the cost model's fit): one rule, so a median means the same number everywhere.
#include <utility>
#include <vector>

namespace shadelab {

// The q-quantile of `values` (0 <= q <= 1) by linear interpolation between the closest ranks
// (Hyndman and Fan's type 7, numpy's and R's default): 0 the least, 1 the largest, 0.5 the
// median, which for an even count is the mean of the two middle values. 0 for no values.
double quantile(std::vector<double> values, double q);

inline double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

} // namespace shadelab
