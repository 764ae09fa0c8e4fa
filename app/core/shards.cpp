#include "core/shards.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <numeric>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/statistics.h"

namespace shadelab {
namespace {

// splitmix64: a fixed, portable sequence (std::shuffle's algorithm is the library's own, so two
// standard libraries would cut different shards from one suite).
std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

constexpr std::uint64_t kShuffleSeed = 0x5ade1ab5u; // fixed: shards must agree across machines

} // namespace

std::string Shard::text() const { return fmt::format("{}/{}", index, count); }

Shard parseShard(const std::string& text, const std::string& option) {
    const auto slash = text.find('/');
    Shard shard;
    const char* begin = text.data();
    const char* end = begin + text.size();
    const auto whole = [](const char* from, const char* to, int& value) {
        const auto [stop, ec] = std::from_chars(from, to, value);
        return ec == std::errc() && stop == to;
    };
    const bool ok = slash != std::string::npos && whole(begin, begin + slash, shard.index) &&
                    whole(begin + slash + 1, end, shard.count);
    if (!ok || shard.count < 1 || shard.index < 1 || shard.index > shard.count ||
        shard.count > 100'000)
        throw Error("{} '{}': expected K/N, shard K of N, with 1 <= K <= N", option, text);
    return shard;
}

std::vector<std::size_t> shardByHash(std::size_t caseCount, const Shard& shard) {
    std::vector<std::size_t> order(caseCount);
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Fisher-Yates with splitmix64 and a fixed seed.
    std::uint64_t state = kShuffleSeed;
    for (std::size_t i = caseCount; i > 1; --i) {
        const std::size_t j = static_cast<std::size_t>(splitmix64(state) % i);
        std::swap(order[i - 1], order[j]);
    }
    std::vector<std::size_t> mine;
    for (std::size_t i = static_cast<std::size_t>(shard.index - 1); i < order.size();
         i += static_cast<std::size_t>(shard.count))
        mine.push_back(order[i]);
    std::sort(mine.begin(), mine.end());
    return mine;
}

std::vector<std::size_t> shardByCost(const std::vector<std::optional<double>>& known,
                                     const Shard& shard) {
    std::vector<double> seen;
    for (const std::optional<double>& c : known)
        if (c) seen.push_back(*c);
    const double unknown = seen.empty() ? 1.0 : median(std::move(seen));
    std::vector<double> cost;
    for (const std::optional<double>& c : known)
        cost.push_back(c.value_or(unknown));
    std::vector<std::size_t> order(cost.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    std::vector<double> load(static_cast<std::size_t>(shard.count), 0.0);
    std::vector<std::size_t> mine;
    for (const std::size_t i : order) {
        const auto least =
            static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
        load[least] += cost[i];
        if (least == static_cast<std::size_t>(shard.index - 1)) mine.push_back(i);
    }
    std::sort(mine.begin(), mine.end());
    return mine;
}

} // namespace shadelab
