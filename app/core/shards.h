#pragma once
// A long job split for the scheduler a team already runs (docs/suite.md, "Shards"): shard K of
// N (1-based, deqp-runner's --fraction N --fraction-start K) takes every Nth item, from the
// Kth, of the items shuffled with a fixed seed, so that shards are disjoint, cover the job and
// balance in expectation on every machine alike; or, given each item's cost from an earlier
// run, the items are dealt costliest first to the shard with the least so far. A suite shards
// its cases (suite/shards.h), the bench its groups (bench/bench_shards.h).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace shadelab {

struct Shard {
    int index = 1;            // K, 1-based
    int count = 1;            // N
    std::string text() const; // "2/4"
    bool operator==(const Shard&) const = default;
};

// "K/N" with 1 <= K <= N; throws Error naming `option`.
Shard parseShard(const std::string& text, const std::string& option);

// The indices (0 .. itemCount - 1) of shard K of N, ascending.
std::vector<std::size_t> shardByHash(std::size_t itemCount, const Shard& shard);

// The indices of shard K of N when item i costs cost[i] (an earlier run's seconds; an item
// without one counts as the median of those known, 1 when none is): costliest first (ties in
// item order), each to the shard with the least so far (ties to the lowest shard): the
// classic LPT rule, within 4/3 of the best split. Ascending.
std::vector<std::size_t> shardByCost(const std::vector<std::optional<double>>& cost,
                                     const Shard& shard);

} // namespace shadelab
