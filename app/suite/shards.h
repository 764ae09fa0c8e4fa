#pragma once
// A suite's shards (docs/suite.md, "Shards"): core/shards.h's split over the expanded cases,
// by a fixed shuffle or by an earlier run's durations.
#include <map>
#include <string>
#include <vector>

#include "core/shards.h"
#include "suite/suite_case.h"

namespace shadelab::suite {

// The indices of shard K of N from the durations of an earlier run (case name -> seconds; a
// case without one counts as the median of those known), dealt longest first.
std::vector<std::size_t> shardByDuration(const std::vector<SuiteCase>& cases,
                                         const std::map<std::string, double>& durations,
                                         const Shard& shard);

} // namespace shadelab::suite
