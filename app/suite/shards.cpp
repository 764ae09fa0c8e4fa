#include "suite/shards.h"

#include <optional>

namespace shadelab::suite {

std::vector<std::size_t> shardByDuration(const std::vector<SuiteCase>& cases,
                                         const std::map<std::string, double>& durations,
                                         const Shard& shard) {
    std::vector<std::optional<double>> cost;
    for (const SuiteCase& c : cases) {
        const auto it = durations.find(c.name);
        cost.push_back(it != durations.end() ? std::optional<double>(it->second) : std::nullopt);
    }
    return shardByCost(cost, shard);
}

} // namespace shadelab::suite
