#include "suite/merge.h"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/process_info.h"
#include "suite/expectations.h"
#include "suite/results.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ShardRun {
    fs::path dir;
    std::string hash, name, shard, split;
    std::size_t suiteCases = 0;
    std::vector<std::size_t> indices;
    std::vector<std::string> names;
    ResultsFile results;
    json report;
    double summedSeconds = 0.0;
};

ShardRun readShard(const fs::path& dir) {
    ShardRun run;
    run.dir = dir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error("{}: not a folder of a suite run", dir.string());
    if (!fs::exists(dir / "run.json", ec)) throw Error("{}: not a suite run (no run.json)", dir.string());
    const json r = readRunFile(dir / "run.json", "a suite run's run.json");
    try {
        run.hash = r.at("hash").get<std::string>();
        run.name = r.at("name").get<std::string>();
        run.suiteCases = r.at("cases").get<std::size_t>();
        run.shard = r.at("shard").get<std::string>();
        run.split = r.at("split").get<std::string>();
        run.indices = r.at("indices").get<std::vector<std::size_t>>();
        run.names = r.at("names").get<std::vector<std::string>>();
    } catch (const json::exception&) {
        throw Error("{}: not a suite run's run.json (a key is missing or of the wrong type)", (dir / "run.json").string());
    }
    if (run.indices.size() != run.names.size())
        throw Error("{}: its indices and names differ in number", (dir / "run.json").string());
    if (!fs::exists(dir / "report.json", ec))
        throw Error("{}: the run did not end (no report.json): --resume it first", dir.string());
    run.report = readRunFile(dir / "report.json", "a suite run's report.json");
    if (!run.report.value("complete", false))
        throw Error("{}: the run was stopped before its end (report.json): --resume it first", dir.string());
    run.results = readResults(dir / "results.csv");
    const std::set<std::string> mine(run.names.begin(), run.names.end());
    std::set<std::string> seen;
    for (const ResultRow& row : run.results.rows) {
        if (!mine.contains(row.name))
            throw Error("{}: results.csv holds {}, which is not one of its shard's cases", dir.string(), row.name);
        if (!seen.insert(row.name).second) throw Error("{}: results.csv holds {} twice", dir.string(), row.name);
        run.summedSeconds += row.seconds;
    }
    if (seen.size() != mine.size())
        throw Error("{}: results.csv holds {} of its shard's {} cases: it was cut short", dir.string(), seen.size(), mine.size());
    return run;
}

} // namespace

int mergeRuns(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& stream) {
    if (dirs.empty()) throw Error("suite merge: name the runs to merge");
    std::error_code ec;
    if (fs::exists(out / "results.csv", ec))
        throw Error("--out {}: holds the results of a run; pick another folder", out.string());
    std::vector<ShardRun> runs;
    for (const fs::path& dir : dirs) runs.push_back(readShard(dir));
    const ShardRun& first = runs.front();
    const std::string count = first.shard.substr(first.shard.find('/') + 1);
    std::map<std::string, const ShardRun*> byShard;
    for (const ShardRun& run : runs) {
        if (run.hash != first.hash)
            throw Error("{}: ran another suite than {} (case list hash {}, not {})", run.dir.string(), first.dir.string(), run.hash,
                        first.hash);
        if (run.shard.substr(run.shard.find('/') + 1) != count || run.split != first.split)
            throw Error("{}: ran shard {} split by {}, {} shard {} split by {}: shards of different splits", run.dir.string(),
                        run.shard, run.split, first.dir.string(), first.shard, first.split);
        const auto [it, fresh] = byShard.emplace(run.shard, &run);
        if (!fresh) throw Error("{} and {} both ran shard {}", it->second->dir.string(), run.dir.string(), run.shard);
    }
    // Every case exactly once.
    std::map<std::size_t, std::pair<const ShardRun*, std::size_t>> byIndex; // suite index -> run, row
    for (const ShardRun& run : runs) {
        std::map<std::string, std::size_t> indexOf;
        for (std::size_t i = 0; i < run.names.size(); ++i) indexOf[run.names[i]] = run.indices[i];
        for (std::size_t row = 0; row < run.results.rows.size(); ++row) {
            const std::size_t index = indexOf.at(run.results.rows[row].name);
            const auto [it, fresh] = byIndex.emplace(index, std::pair{&run, row});
            if (!fresh)
                throw Error("case {} is in both {} and {}", run.results.rows[row].name, it->second.first->dir.string(),
                            run.dir.string());
        }
    }
    if (byIndex.size() != first.suiteCases) {
        std::vector<std::string> missing;
        const int shards = std::stoi(count);
        for (int k = 1; k <= shards; ++k)
            if (!byShard.contains(fmt::format("{}/{}", k, shards))) missing.push_back(fmt::format("{}/{}", k, shards));
        if (missing.empty())
            throw Error("the runs hold {} of the suite's {} cases, though every shard is there: they were cut from "
                        "different --durations files", byIndex.size(), first.suiteCases);
        throw Error("the runs hold {} of the suite's {} cases: shard{} {} {} missing", byIndex.size(), first.suiteCases,
                    missing.size() == 1 ? "" : "s", fmt::join(missing, ", "), missing.size() == 1 ? "is" : "are");
    }

    // The merged run, in the suite's order; each row keeps its own provenance.
    std::vector<ResultRow> rows;
    std::vector<Provenance> rowProvenance;
    for (const auto& [index, where] : byIndex) {
        rows.push_back(where.first->results.rows[where.second]);
        rowProvenance.push_back(where.first->results.provenance[where.second]);
    }
    const ResultsText text = resultsText(rows, rowProvenance);
    double longest = 0.0, total = 0.0;
    json shards = json::array();
    for (const ShardRun& run : runs) {
        longest = std::max(longest, run.summedSeconds);
        total += run.summedSeconds;
        shards.push_back({{"folder", run.dir.string()},
                          {"shard", run.shard},
                          {"cases", run.names.size()},
                          {"summed_case_seconds", run.summedSeconds},
                          {"seconds", run.report.value("seconds", 0.0)},
                          {"provenance", run.report.value("provenance", json::object())}});
    }
    const double mean = total / static_cast<double>(runs.size());
    // The merged run's wall time is its longest shard's (they ran side by side, or so a
    // scheduler means them to); its workers are all the shards'.
    double longestSeconds = 0.0, workerStartSeconds = 0.0;
    int jobs = 0, workersStarted = 0;
    for (const ShardRun& run : runs) {
        longestSeconds = std::max(longestSeconds, run.report.value("seconds", 0.0));
        jobs += run.report.value("jobs", 0);
        workersStarted += run.report.value("workers_started", 0);
        workerStartSeconds += run.report.value("worker_start_seconds", 0.0);
    }
    const double balance = mean > 0.0 ? longest / mean : 1.0;

    RunReport report{.suiteName = first.name,
                     .suiteFile = first.report.value("suite", json::object()).value("file", std::string()),
                     .suiteHash = first.hash,
                     .cases = first.suiteCases,
                     .suiteCases = first.suiteCases,
                     .shard = "1/1",
                     .seconds = longestSeconds,
                     .jobs = jobs,
                     .workersStarted = workersStarted,
                     .workerStartSeconds = workerStartSeconds,
                     .mergedShards = static_cast<int>(runs.size()),
                     .complete = true,
                     .provenance = startProvenance()};
    for (const ShardRun& run : runs) {
        const json drivers = run.report.value("provenance", json::object()).value("drivers", json::object());
        for (const auto& [backend, driver] : drivers.items())
            if (driver.is_string()) report.provenance.drivers.emplace(backend, driver.get<std::string>());
    }
    json document = reportJson(report, rows);
    document["merged"] = {{"shards", shards}, {"split", first.split}, {"longest_over_mean", balance}};
    std::string md = reportMarkdown(report, rows);
    md += fmt::format("\n## Shards\n\nSplit by {}; the longest shard's summed case durations are {:.2f}x the mean.\n\n"
                      "| shard | folder | cases | summed case durations | machine | commit |\n|---|---|---|---|---|---|\n",
                      first.split, balance);
    for (const ShardRun& run : runs) {
        const json p = run.report.value("provenance", json::object());
        md += fmt::format("| {} | `{}` | {} | {:.3f} s | {} | {} |\n", run.shard, run.dir.string(), run.names.size(),
                          run.summedSeconds, p.value("machine", std::string()), p.value("commit", std::string()));
    }
    // The failures' heat maps and logs come along, so the merged report's links work.
    for (const auto& [index, where] : byIndex) {
        const ResultRow& row = where.first->results.rows[where.second];
        std::vector<std::string> attached;
        if (!row.heatmap.empty()) attached.push_back(row.heatmap);
        if (const auto log = row.detail.rfind("(log: "); log != std::string::npos && row.detail.back() == ')')
            attached.push_back(row.detail.substr(log + 6, row.detail.size() - log - 7));
        for (const std::string& file : attached) {
            const fs::path from = where.first->dir / file, to = out / file;
            // Only files inside the shard's folder: a results.csv is read as a stranger's.
            if (fs::path(file).is_absolute() || file.find("..") != std::string::npos || !fs::is_regular_file(from, ec)) continue;
            fs::create_directories(to.parent_path(), ec);
            fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
            if (ec) throw Error("{}: cannot copy it to {}: {}", from.string(), to.string(), ec.message());
        }
    }
    FileSet files;
    files.stage(out / "results.csv", text.results);
    files.stage(out / "failures.csv", text.failures);
    files.stage(out / "report.json", document.dump(2) + "\n");
    files.stage(out / "report.md", md);
    files.commit();
    const RunCounts counts = countRows(rows);
    stream << fmt::format("suite {}: {} shards merged: {} cases: {}; the longest shard's summed case durations {:.2f}x the mean; {}\n",
                          first.name, runs.size(), rows.size(), countsText(counts), balance,
                          counts.failing == 0 ? "nothing unexpected"
                                              : fmt::format("{} unexpected, in {}", counts.failing, (out / "failures.csv").string()));
    return counts.failing == 0 ? 0 : 1;
}

} // namespace shadelab::suite
