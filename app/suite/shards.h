#pragma once
// A suite split for the scheduler a team already runs (docs/suite.md, "Shards"): shard K of N
// (1-based, deqp-runner's --fraction N --fraction-start K) takes every Nth case, from the Kth,
// of the expanded list shuffled with a fixed seed, so that shards are disjoint, cover the suite
// and balance in expectation on every machine alike; or, given a previous run's durations, the
// cases are dealt longest first to the shard with the least so far (balanced even for small
// suites).
#include <map>
#include <string>
#include <vector>

#include "suite/suite_case.h"

namespace shadelab::suite {

struct Shard {
    int index = 1; // K, 1-based
    int count = 1; // N
    std::string text() const; // "2/4"
};

// "K/N" with 1 <= K <= N; throws Error naming `option`.
Shard parseShard(const std::string& text, const std::string& option);

// The indices (into the expanded list) of shard K of N, ascending.
std::vector<std::size_t> shardByHash(std::size_t caseCount, const Shard& shard);

// The same from the durations of an earlier run (case name -> seconds; a case without one
// counts as the median of those known).
std::vector<std::size_t> shardByDuration(const std::vector<SuiteCase>& cases, const std::map<std::string, double>& durations,
                                         const Shard& shard);

} // namespace shadelab::suite
