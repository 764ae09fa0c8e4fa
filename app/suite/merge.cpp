#include "suite/merge.h"

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/inside.h"
#include "core/process_info.h"
#include "core/text.h"
#include "suite/attachments.h"
#include "suite/expectations.h"
#include "suite/junit.h"
#include "suite/report_html.h"
#include "suite/results.h"
#include "suite/run_record.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ShardRun {
    fs::path dir;
    RunRecord run;
    ReportRecord report;
    ResultsFile results;
    std::vector<std::string> attached; // heat maps and logs to copy, relative to dir
    double summedSeconds = 0.0;
};

// A failure's heat map and log, as a run writes them: heatmaps/CASE.png and logs/CASE.log. A
// row naming anything else is refused (its name comes from a stranger's file).
void checkAttachment(const fs::path& dir, const ResultRow& row, const std::string& file,
                     const std::string& expected, std::vector<std::string>& attached) {
    if (file != expected)
        throw Error("{}: case {} names '{}' where its run writes {}",
                    (dir / "results.csv").string(), row.name, excerpt(file), expected);
    const std::string what = fmt::format("{}: case {}", (dir / file).string(), row.name);
    switch (entryInside(dir, file, what)) {
    case EntryKind::RegularFile:
        attached.push_back(file);
        return;
    case EntryKind::Missing:
        return; // not kept with the shard: the merged row names it all the same
    case EntryKind::Link:
        readFileInside(dir, file, 0, what);
        return; // throws, naming the link
    default:
        throw Error("{}: is not a regular file", what);
    }
}

ShardRun readShard(const fs::path& dir) {
    ShardRun run;
    run.dir = dir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error("{}: not a folder of a suite run", dir.string());
    if (entryInside(dir, "run.json", dir.string()) == EntryKind::Missing)
        throw Error("{}: not a suite run (no run.json)", dir.string());
    run.run = readRunRecord(dir);
    if (entryInside(dir, "report.json", dir.string()) == EntryKind::Missing)
        throw Error("{}: the run did not end (no report.json): --resume it first", dir.string());
    run.report = readReportRecord(dir);
    if (!run.report.complete)
        throw Error("{}: the run was stopped before its end (report.json): --resume it first",
                    dir.string());
    run.results = readResults(dir, "results.csv");
    const std::set<std::string> mine(run.run.names.begin(), run.run.names.end());
    if (mine.size() != run.run.names.size())
        throw Error("{}: names a case twice", (dir / "run.json").string());
    std::set<std::string> seen;
    for (const ResultRow& row : run.results.rows) {
        if (!mine.contains(row.name))
            throw Error("{}: results.csv holds {}, which is not one of its shard's cases",
                        dir.string(), excerpt(row.name));
        if (!seen.insert(row.name).second)
            throw Error("{}: results.csv holds {} twice", dir.string(), row.name);
        run.summedSeconds += row.seconds;
        if (!row.heatmap.empty()) {
            checkAttachment(dir, row, row.heatmap, heatmapFile(row.name), run.attached);
            // The two images compared go with their heat map, by the same name.
            for (const std::string& image : {actualFile(row.name), expectedFile(row.name)})
                checkAttachment(dir, row, image, image, run.attached);
        }
        if (const auto log = notedLog(row.detail))
            checkAttachment(dir, row, *log, logFile(row.name), run.attached);
    }
    if (seen.size() != mine.size())
        throw Error("{}: results.csv holds {} of its shard's {} cases: it was cut short",
                    dir.string(), seen.size(), mine.size());
    return run;
}

// "2/8, 5/8 and 7/8", at most ten named.
std::string shardList(const std::vector<std::string>& shards) {
    constexpr std::size_t kNamed = 10;
    if (shards.size() <= kNamed) return fmt::format("{}", fmt::join(shards, ", "));
    return fmt::format("{} and {} more", fmt::join(shards.begin(), shards.begin() + kNamed, ", "),
                       shards.size() - kNamed);
}

// Each shard once, all of one suite and one split: the shards by their index.
std::map<int, const ShardRun*> shardsByIndex(const std::vector<ShardRun>& runs) {
    const ShardRun& first = runs.front();
    std::map<int, const ShardRun*> byShard;
    for (const ShardRun& run : runs) {
        if (run.run.hash != first.run.hash)
            throw Error("{}: ran another suite than {} (case list hash {}, not {})",
                        run.dir.string(), first.dir.string(), excerpt(run.run.hash),
                        excerpt(first.run.hash));
        if (run.run.cases != first.run.cases)
            throw Error("{}: its suite has {} cases, {}'s {}", run.dir.string(), run.run.cases,
                        first.dir.string(), first.run.cases);
        if (run.run.shard.count != first.run.shard.count || run.run.split != first.run.split)
            throw Error(
                "{}: ran shard {} split by {}, {} shard {} split by {}: shards of different splits",
                run.dir.string(), run.run.shard.text(), run.run.split, first.dir.string(),
                first.run.shard.text(), first.run.split);
        const auto [it, fresh] = byShard.emplace(run.run.shard.index, &run);
        if (!fresh)
            throw Error("{} and {} both ran shard {}", it->second->dir.string(), run.dir.string(),
                        run.run.shard.text());
    }
    return byShard;
}

// Where each of the suite's cases was run: suite index -> run, row. No case twice.
using CasePlaces = std::map<std::size_t, std::pair<const ShardRun*, std::size_t>>;
CasePlaces placeCases(const std::vector<ShardRun>& runs) {
    CasePlaces byIndex;
    std::map<std::string, const ShardRun*> byName;
    for (const ShardRun& run : runs) {
        std::map<std::string, std::size_t> indexOf;
        for (std::size_t i = 0; i < run.run.names.size(); ++i)
            indexOf[run.run.names[i]] = run.run.indices[i];
        for (std::size_t row = 0; row < run.results.rows.size(); ++row) {
            const std::string& name = run.results.rows[row].name;
            const auto [named, freshName] = byName.emplace(name, &run);
            if (!freshName)
                throw Error("case {} is in both {} and {}", name, named->second->dir.string(),
                            run.dir.string());
            const auto [it, fresh] = byIndex.emplace(indexOf.at(name), std::pair{&run, row});
            if (!fresh)
                throw Error("case {} of {} and case {} of {} are both the suite's case {}", name,
                            run.dir.string(),
                            it->second.first->results.rows[it->second.second].name,
                            it->second.first->dir.string(), it->first);
        }
    }
    return byIndex;
}

// No case in none of the shards: a missing shard is named.
void refuseMissingCases(const CasePlaces& byIndex, const std::map<int, const ShardRun*>& byShard,
                        const RunRecord& first) {
    if (byIndex.size() == first.cases) return;
    const int count = first.shard.count;
    std::vector<std::string> missing;
    for (int k = 1; k <= count; ++k)
        if (!byShard.contains(k)) missing.push_back(Shard{k, count}.text());
    if (missing.empty())
        throw Error("the runs hold {} of the suite's {} cases, though every shard is there: "
                    "they were cut from "
                    "different --durations files",
                    byIndex.size(), first.cases);
    throw Error("the runs hold {} of the suite's {} cases: shard{} {} {} missing", byIndex.size(),
                first.cases, missing.size() == 1 ? "" : "s", shardList(missing),
                missing.size() == 1 ? "is" : "are");
}

// The merged run's rows, in the suite's order; each row keeps its own provenance.
struct MergedRows {
    std::vector<ResultRow> rows;
    std::vector<const Provenance*> provenance;
};
MergedRows mergedRows(const CasePlaces& byIndex) {
    MergedRows merged;
    for (const auto& [index, where] : byIndex) {
        merged.rows.push_back(where.first->results.rows[where.second]);
        merged.provenance.push_back(where.first->results.provenance[where.second].get());
    }
    return merged;
}

// The longest shard's summed case durations over the mean (1 when nothing took time).
double shardBalance(const std::vector<ShardRun>& runs) {
    double longest = 0.0, total = 0.0;
    for (const ShardRun& run : runs) {
        longest = std::max(longest, run.summedSeconds);
        total += run.summedSeconds;
    }
    const double mean = total / static_cast<double>(runs.size());
    return mean > 0.0 ? longest / mean : 1.0;
}

json shardsJson(const std::vector<ShardRun>& runs) {
    json shards = json::array();
    for (const ShardRun& run : runs)
        shards.push_back({{"folder", run.dir.string()},
                          {"shard", run.run.shard.text()},
                          {"cases", run.run.names.size()},
                          {"summed_case_seconds", run.summedSeconds},
                          {"seconds", run.report.seconds},
                          {"provenance", provenanceJson(run.report.provenance)}});
    return shards;
}

RunReport mergedReport(const std::vector<ShardRun>& runs) {
    const ShardRun& first = runs.front();
    // The merged run's wall time is its longest shard's (they ran side by side, or so a
    // scheduler means them to); its workers are all the shards'.
    double longestSeconds = 0.0, workerStartSeconds = 0.0;
    int jobs = 0, workersStarted = 0;
    for (const ShardRun& run : runs) {
        longestSeconds = std::max(longestSeconds, run.report.seconds);
        jobs += run.report.jobs;
        workersStarted += run.report.workersStarted;
        workerStartSeconds += run.report.workerStartSeconds;
    }
    RunReport report{.suiteName = first.run.name,
                     .suiteFile = first.report.suiteFile,
                     .suiteHash = first.run.hash,
                     .cases = first.run.cases,
                     .suiteCases = first.run.cases,
                     .shard = "1/1",
                     .seconds = longestSeconds,
                     .jobs = jobs,
                     .workersStarted = workersStarted,
                     .workerStartSeconds = workerStartSeconds,
                     .mergedShards = static_cast<int>(runs.size()),
                     .complete = true,
                     .provenance = startProvenance()};
    for (const ShardRun& run : runs)
        for (const auto& [backend, driver] : run.report.provenance.drivers)
            report.provenance.drivers.emplace(backend, driver);
    return report;
}

// report.md's "Shards" section.
std::string shardsMarkdown(const std::vector<ShardRun>& runs, double balance) {
    std::string md =
        fmt::format("\n## Shards\n\nSplit by {}; the longest shard's summed case durations are "
                    "{:.2f}x the mean.\n\n"
                    "| shard | folder | cases | summed case durations | machine | commit "
                    "|\n|---|---|---|---|---|---|\n",
                    runs.front().run.split, balance);
    for (const ShardRun& run : runs) {
        const Provenance& p = run.report.provenance;
        md += fmt::format("| {} | `{}` | {} | {:.3f} s | {} | {} |\n", run.run.shard.text(),
                          run.dir.string(), run.run.names.size(), run.summedSeconds,
                          markdownCell(p.machine), markdownCell(p.commit));
    }
    return md;
}

// The failures' heat maps and logs come along, so the merged report's links work: each read
// inside its shard's folder (no link followed) and written inside --out, with the rest.
void stageAttachments(FileSet& files, const std::vector<ShardRun>& runs, const fs::path& out) {
    constexpr std::uintmax_t kMaxAttachmentBytes = 512u << 20;
    for (const ShardRun& run : runs)
        for (const std::string& file : run.attached)
            files.stageInside(
                out, file,
                readFileInside(run.dir, file, kMaxAttachmentBytes, (run.dir / file).string()));
}

// report.html's: the attachments are the ones staged beside it; the shards' cases are not
// known here (only their names), so no compare command.
HtmlReportOptions htmlOptions(const std::vector<ShardRun>& runs, const RunReport& report) {
    auto attached = std::make_shared<std::set<std::string>>();
    for (const ShardRun& run : runs)
        attached->insert(run.attached.begin(), run.attached.end());
    HtmlReportOptions options;
    options.suiteName = report.suiteName;
    options.suiteFile = report.suiteFile;
    options.kept = [attached](const std::string& file) { return attached->contains(file); };
    return options;
}

} // namespace

int mergeRuns(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& stream) {
    if (dirs.empty()) throw Error("suite merge: name the runs to merge");
    std::error_code ec;
    if (fs::exists(fs::symlink_status(out / "results.csv", ec)))
        throw Error("--out {}: holds the results of a run; pick another folder", out.string());
    std::vector<ShardRun> runs;
    for (const fs::path& dir : dirs)
        runs.push_back(readShard(dir));
    const ShardRun& first = runs.front();
    const std::map<int, const ShardRun*> byShard = shardsByIndex(runs);
    // Every case exactly once.
    const CasePlaces byIndex = placeCases(runs);
    refuseMissingCases(byIndex, byShard, first.run);

    const MergedRows merged = mergedRows(byIndex);
    const std::vector<ResultRow>& rows = merged.rows;
    const ResultsText text = resultsText(rows, merged.provenance);
    const double balance = shardBalance(runs);
    const RunReport report = mergedReport(runs);
    json document = reportJson(report, rows);
    document["merged"] = {
        {"shards", shardsJson(runs)}, {"split", first.run.split}, {"longest_over_mean", balance}};
    const std::string md = reportMarkdown(report, rows) + shardsMarkdown(runs, balance);
    FileSet files;
    stageAttachments(files, runs, out);
    files.stage(out / "results.csv", text.results);
    files.stage(out / "failures.csv", text.failures);
    files.stage(out / "report.json", document.dump(2) + "\n");
    files.stage(out / "report.md", md);
    JunitOptions junit;
    junit.suiteName = report.suiteName;
    files.stage(out / "junit.xml", junitXml(rows, report.provenance, junit));
    files.stage(out / "report.html",
                htmlReport(rows, report.provenance, htmlOptions(runs, report)));
    files.commit();
    const RunCounts counts = countRows(rows);
    stream << fmt::format("suite {}: {} shards merged: {} cases: {}; the longest shard's summed "
                          "case durations {:.2f}x the mean; {}\n",
                          first.run.name, runs.size(), rows.size(), countsText(counts), balance,
                          counts.failing == 0 ? "nothing unexpected"
                                              : fmt::format("{} unexpected, in {}", counts.failing,
                                                            (out / "failures.csv").string()));
    return counts.failing == 0 ? 0 : 1;
}

} // namespace shadelab::suite
