#pragma once
// Where an axis's ticks go: round values (1, 2 or 5 x 10^k) on a linear or a log axis, and a
// log axis's lighter lines between them.
#include <vector>

namespace shadelab::plot {

// Tick values. Linear: multiples of 1, 2 or 5 x 10^k, about `targetCount` of them inside
// [min, max]. Log (0 < min): 1-2-5 in each decade for up to 2.5 decades, decades up to 12, then
// every n-th decade; a range too narrow for two such values gets linear ticks.
std::vector<double> linearTicks(double min, double max, int targetCount = 6);
std::vector<double> logTicks(double min, double max);
// The lighter lines of a log axis (0 < min): 1..9 x 10^k inside [min, max] that are not among
// `ticks`.
std::vector<double> logMinorTicks(double min, double max, const std::vector<double>& ticks);

} // namespace shadelab::plot
