#pragma once
// A suite run's files in --out DIR (docs/suite.md, "What a run writes"):
//   results.csv    a row per case: its status, the comparison's figures, the duration, and the
//                  provenance columns of bench.csv; appended (and flushed to disk) as each case
//                  ends, rewritten in the suite's order when the run completes
//   failures.csv   the rows whose status fails the run (deqp-runner's name and use: it serves
//                  as the next run's --baseline)
//   heatmaps/CASE.png   the difference picture of each failing comparison
//   logs/CASE.log       what a crashed or timed-out worker wrote to stderr
//   report.json, report.md  the counts, the failures and the provenance
//   run.json       the suite's file, name and case-list hash: what --resume checks
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/image_compare.h"
#include "core/process_info.h"

namespace shadelab::suite {

struct ResultRow {
    std::string name;
    std::string status;   // one of kStatuses
    std::string expected; // the baseline's status, or ""
    std::optional<CompareResult> comparison;
    double seconds = 0.0;
    std::string detail;
    std::string heatmap; // relative to the output folder, or ""
    std::string driver;
};

// The header line of results.csv and failures.csv, and one row (each ending in "\n").
std::string resultsHeader();
std::string resultLine(const ResultRow& row, const Provenance& provenance);

// results.csv and failures.csv holding `rows` in their order, each with its own provenance.
struct ResultsText {
    std::string results, failures;
};
ResultsText resultsText(const std::vector<ResultRow>& rows,
                        const std::vector<const Provenance*>& provenance);

// The rows of a results.csv (or failures.csv), in file order; a last line cut short (a write
// the machine did not finish) is left out, and `completeBytes` says where the complete lines end.
// Throws Error naming `file` if it is not a results file.
struct ResultsFile {
    std::vector<ResultRow> rows;
    // Each row's; rows of one run share one (a file of a million rows holds a few machines).
    std::vector<std::shared_ptr<const Provenance>> provenance;
    std::size_t completeBytes = 0;
};
ResultsFile readResults(const std::filesystem::path& file);
// The same for NAME inside FOLDER, a folder whose contents a stranger wrote (a shard, the run
// folder --resume continues): no symbolic link is followed (core/inside.h).
ResultsFile readResults(const std::filesystem::path& folder, const std::string& name);
// The rows of results.csv's text; `what` names it in messages. Memory: the rows, not the lines.
ResultsFile parseResults(std::string_view text, const std::string& what);

struct RunCounts {
    std::map<std::string, int> byStatus;
    int total = 0;
    int failing = 0; // rows whose status fails the run
};
RunCounts countRows(const std::vector<ResultRow>& rows);
std::string countsText(const RunCounts& counts); // "130 pass, 2 warn, 1 expected-fail"

struct RunReport {
    std::string suiteName, suiteFile, suiteHash;
    std::size_t cases = 0;      // this run's (its shard's)
    std::size_t suiteCases = 0; // in the suite
    std::string shard = "1/1";
    double seconds = 0.0;            // wall time of this run (not of a resumed run's first part)
    int jobs = 0;                    // workers at once
    int workersStarted = 0;          // in all (a crashed or timed-out worker is replaced)
    double workerStartSeconds = 0.0; // their start-up, summed (not in any case's duration)
    int mergedShards = 0;            // suite merge's report: the shards it merged
    bool complete = true;            // false when a signal stopped the run
    Provenance provenance;
};
nlohmann::json reportJson(const RunReport& report, const std::vector<ResultRow>& rows);
// A value for a Markdown table's cell: '|' escaped, control bytes as \xNN (a stranger's line
// break would end the row).
std::string markdownCell(std::string_view text);
std::string reportMarkdown(const RunReport& report, const std::vector<ResultRow>& rows);

} // namespace shadelab::suite
