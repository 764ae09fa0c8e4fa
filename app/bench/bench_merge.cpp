#include "bench/bench_merge.h"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "bench/bench_table.h"
#include "core/error.h"
#include "core/inside.h"
#include "core/process_info.h"

namespace shadelab::bench {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

struct ShardFile {
    std::string name; // as given, for messages
    json config;
    BenchResults results;
};

ShardFile readShardFile(const fs::path& argument) {
    const fs::path path = benchJsonOf(argument);
    ShardFile file;
    file.name = path.string();
    std::error_code ec;
    if (fs::is_directory(argument, ec)) {
        // A shard's folder, from a job the merge does not trust: its bench.json, no link followed.
        const std::vector<std::uint8_t> text =
            readFileInside(argument, "bench.json", std::uintmax_t{1} << 30, "--merge " + file.name);
        file.results = resultsFromText(
            std::string_view(reinterpret_cast<const char*>(text.data()), text.size()),
            "--merge " + file.name);
    } else {
        file.results = readBenchJson(path, "--merge " + file.name);
    }
    if (file.results.shards.empty())
        throw Error(
            "--merge {}: has no shard record (written before `bench --shard`): run the shard again",
            file.name);
    if (file.results.shards.size() != 1)
        throw Error("--merge {}: is a merge of {} shards already; merge the shards' own files",
                    file.name, file.results.shards.size());
    // The matrix as bench.json writes it: the same for every shard of one matrix.
    file.config = jsonDocument(file.results)["config"];
    return file;
}

// The first setting in which two configs differ: "frames 10 against 5".
std::string firstDifference(const json& a, const json& b) {
    for (const auto& [key, value] : a.items()) {
        if (!b.contains(key)) return fmt::format("{} {} against none", key, value.dump());
        if (b[key] != value)
            return fmt::format("{} {} against {}", key, value.dump(), b[key].dump());
    }
    for (const auto& [key, value] : b.items())
        if (!a.contains(key)) return fmt::format("{} none against {}", key, value.dump());
    return "";
}

// The shards by index: one matrix, one N, one kind of split, each shard once and none missing.
std::map<int, const ShardFile*> shardsOfOneSplit(const std::vector<ShardFile>& files) {
    const ShardFile& first = files.front();
    const int count = first.results.shards.front().shard.count;
    std::map<int, const ShardFile*> byIndex;
    for (const ShardFile& file : files) {
        const ShardRecord& record = file.results.shards.front();
        if (file.config != first.config)
            throw Error("--merge {}: another matrix than {} ({})", file.name, first.name,
                        firstDifference(first.config, file.config));
        if (record.shard.count != count)
            throw Error("--merge {}: is shard {}, of another split than {} (shard {})", file.name,
                        record.shard.text(), first.name, first.results.shards.front().shard.text());
        if (record.split != first.results.shards.front().split)
            throw Error("--merge {}: shard {} was cut by {}, {} by {}", file.name,
                        record.shard.text(), record.split, first.name,
                        first.results.shards.front().split);
        const auto [it, fresh] = byIndex.emplace(record.shard.index, &file);
        if (!fresh)
            throw Error("--merge {}: shard {} is given twice (also {})", file.name,
                        record.shard.text(), it->second->name);
    }
    std::vector<std::string> missing;
    for (int k = 1; k <= count; ++k)
        if (!byIndex.contains(k)) missing.push_back(Shard{k, count}.text());
    if (!missing.empty())
        throw Error("--merge: shard{} {} {} missing", missing.size() > 1 ? "s" : "",
                    fmt::join(missing, ", "), missing.size() > 1 ? "are" : "is");
    return byIndex;
}

// A shard's rows are exactly the cells of its groups.
void checkShardRows(const ShardFile& file, const std::vector<BenchCell>& cells) {
    const ShardRecord& record = file.results.shards.front();
    std::set<std::string> mine; // the record's groups (a file's list may be long)
    for (const BenchGroup& group : record.groups)
        mine.insert(group.text());
    std::multiset<std::string> expected, found;
    for (const BenchCell& cell : cells)
        if (mine.contains(groupOf(cell).text())) expected.insert(cell.label());
    for (const BenchRow& row : file.results.rows)
        found.insert(row.cell.label());
    if (found != expected) {
        std::vector<std::string> absent, extra;
        std::set_difference(expected.begin(), expected.end(), found.begin(), found.end(),
                            std::back_inserter(absent));
        std::set_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                            std::back_inserter(extra));
        throw Error(
            "--merge {}: shard {} holds {} rows where its groups have {} cells ({})", file.name,
            record.shard.text(), found.size(), expected.size(),
            !absent.empty()
                ? fmt::format("no row for {}", absent.front())
                : fmt::format("{} is not a cell of its groups, or is there twice", extra.front()));
    }
}

// Which shard measured each group: every group of the matrix in exactly one shard, each shard's
// rows exactly its groups' cells.
std::map<std::string, const ShardFile*> groupOwners(const std::map<int, const ShardFile*>& byIndex,
                                                    const BenchConfig& config) {
    const std::vector<BenchCell> cells = expandMatrix(config);
    std::map<std::string, const ShardFile*> owner;
    for (const auto& [index, file] : byIndex) {
        const ShardRecord& record = file->results.shards.front();
        for (const BenchGroup& group : record.groups) {
            const auto [it, fresh] = owner.emplace(group.text(), file);
            if (!fresh)
                throw Error("--merge {}: group {} is in shard {} and in shard {} ({}): shards cut "
                            "differently (another "
                            "--durations file?)",
                            file->name, group.text(),
                            it->second->results.shards.front().shard.text(), record.shard.text(),
                            it->second->name);
        }
        checkShardRows(*file, cells);
    }
    for (const BenchGroup& group : benchGroups(config))
        if (!owner.contains(group.text()))
            throw Error("--merge: group {} is in no shard: shards cut differently (another "
                        "--durations file?)",
                        group.text());
    return owner;
}

// Rows in the matrix's order (group by group), each naming its shard's record.
void mergeRows(const std::map<int, const ShardFile*>& byIndex,
               const std::map<std::string, const ShardFile*>& owner, BenchResults& merged) {
    std::map<std::string, std::vector<const BenchRow*>> rowsOf; // by group, in each shard's order
    for (const auto& [index, file] : byIndex)
        for (const BenchRow& row : file->results.rows)
            rowsOf[groupOf(row.cell).text()].push_back(&row);
    for (const BenchGroup& group : benchGroups(merged.config)) {
        const std::size_t record = static_cast<std::size_t>(
            owner.at(group.text())->results.shards.front().shard.index - 1);
        for (const BenchRow* row : rowsOf[group.text()]) {
            merged.rows.push_back(*row);
            merged.rows.back().shard = record;
        }
    }
}

// The exact images each shard used, once each (shards of one scene share them); the seconds.
void mergeExactImages(const std::map<int, const ShardFile*>& byIndex, BenchResults& merged) {
    std::set<std::string> exactStems;
    for (const auto& [index, file] : byIndex) {
        for (const ExactImage& image : file->results.exactImages)
            if (exactStems.insert(exactImageStem(image.scene, image.size, image.lights)).second)
                merged.exactImages.push_back(image);
        merged.totalSeconds += file->results.totalSeconds;
    }
}

} // namespace

fs::path benchJsonOf(const fs::path& shard) {
    std::error_code ec;
    return fs::is_directory(shard, ec) ? shard / "bench.json" : shard;
}

BenchResults mergeShards(const std::vector<fs::path>& arguments, std::vector<fs::path>* folders) {
    if (arguments.empty())
        throw Error("--merge: name the shards' bench.json files or --out folders");
    std::vector<ShardFile> files;
    for (const fs::path& argument : arguments)
        files.push_back(readShardFile(argument));
    const std::map<int, const ShardFile*> byIndex = shardsOfOneSplit(files);

    BenchResults merged;
    merged.config = files.front().results.config;
    merged.provenance = startProvenance();
    const std::map<std::string, const ShardFile*> owner = groupOwners(byIndex, merged.config);
    for (const auto& [index, file] : byIndex) {
        merged.shards.push_back(file->results.shards.front());
        if (folders) {
            const fs::path folder = fs::path(file->name).parent_path();
            folders->push_back(folder.empty() ? fs::path(".") : folder);
        }
    }
    mergeRows(byIndex, owner, merged);
    mergeExactImages(byIndex, merged);
    for (const ShardRecord& record : merged.shards)
        for (const auto& [backend, driver] : record.provenance.drivers)
            merged.provenance.drivers.emplace(backend, driver);
    return merged;
}

} // namespace shadelab::bench
