#include "suite/shards.h"

#include <algorithm>

namespace shadelab::suite {

std::vector<std::size_t> shardByDuration(const std::vector<SuiteCase>& cases, const std::map<std::string, double>& durations,
                                         const Shard& shard) {
    std::vector<double> known;
    for (const SuiteCase& c : cases)
        if (const auto it = durations.find(c.name); it != durations.end()) known.push_back(it->second);
    double median = 1.0;
    if (!known.empty()) {
        std::sort(known.begin(), known.end());
        median = known[known.size() / 2];
    }
    std::vector<double> cost(cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto it = durations.find(cases[i].name);
        cost[i] = it != durations.end() ? it->second : median;
    }
    return shardByCost(cost, shard);
}

} // namespace shadelab::suite
