#include "suite/results.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/inside.h"
#include "core/text.h"
#include "suite/expectations.h"
#include "suite/suite_case.h"

namespace shadelab::suite {
namespace {

using nlohmann::json;

const std::vector<std::string> kColumns{"case",
                                        "status",
                                        "expected",
                                        "pixels",
                                        "max_error",
                                        "mean_error",
                                        "rmse",
                                        "psnr",
                                        "failing_pixels",
                                        "failing_percent",
                                        "warning_pixels",
                                        "only_first",
                                        "only_second",
                                        "duration_s",
                                        "detail",
                                        "heatmap",
                                        "shadelab_version",
                                        "commit",
                                        "date",
                                        "command_line",
                                        "machine",
                                        "driver"};

double numberFrom(const std::string& text, const std::string& where) {
    if (text == "inf") return kInfinity;
    if (text == "-inf") return -kInfinity;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        throw Error("{}: '{}' is not a number", where, excerpt(text));
    return value;
}

// A whole number of at most `maximum` (a pixel count: at most an image's 64 Mpixel).
std::size_t countFrom(const std::string& text, const std::string& where, const char* column,
                      std::size_t maximum) {
    std::size_t value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value > maximum)
        throw Error("{}: {} '{}' is not a whole number from 0 to {}", where, column, excerpt(text),
                    maximum);
    return value;
}

constexpr std::uintmax_t kMaxResultsBytes = 1u << 30;
constexpr std::size_t kMaxPixels = std::size_t{1} << 26; // core/image.h's limit

} // namespace

std::string resultsHeader() { return csvLine(kColumns); }

std::string resultLine(const ResultRow& row, const Provenance& p) {
    std::vector<std::string> f{row.name, row.status, row.expected};
    if (const auto& c = row.comparison) {
        f.insert(f.end(), {std::to_string(c->pixelCount()), numberText(c->maxError),
                           numberText(c->meanError), numberText(c->rmse), numberText(c->psnr),
                           std::to_string(c->failingPixels), numberText(c->failingPercent()),
                           std::to_string(c->warningPixels),
                           c->coveredOnlyInA ? std::to_string(*c->coveredOnlyInA) : "",
                           c->coveredOnlyInB ? std::to_string(*c->coveredOnlyInB) : ""});
    } else {
        f.insert(f.end(), 10, "");
    }
    f.insert(f.end(), {fmt::format("{:.3f}", row.seconds), row.detail, row.heatmap, p.version,
                       p.commit, p.date, p.commandLine, p.machine, row.driver});
    return csvLine(f);
}

ResultsText resultsText(const std::vector<ResultRow>& rows,
                        const std::vector<const Provenance*>& provenance) {
    ResultsText text{resultsHeader(), resultsHeader()};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::string line = resultLine(rows[i], *provenance[i]);
        text.results += line;
        if (failsTheRun(rows[i].status)) text.failures += line;
    }
    return text;
}

ResultsFile readResults(const std::filesystem::path& file) {
    return parseResults(textOf(readRegularFile(file, kMaxResultsBytes, file.string())),
                        file.string());
}

ResultsFile readResults(const std::filesystem::path& folder, const std::string& name) {
    const std::string what = (folder / name).string();
    return parseResults(textOf(readFileInside(folder, name, kMaxResultsBytes, what)), what);
}

namespace {

// A row's comparison columns (pixels to only_second), present when `pixels` is.
CompareResult comparisonFrom(const std::vector<std::string>& r, const std::string& where) {
    CompareResult c;
    c.width = static_cast<int>(countFrom(r[3], where, "pixels", kMaxPixels));
    c.height = 1;
    c.maxError = numberFrom(r[4], where);
    c.meanError = numberFrom(r[5], where);
    c.rmse = numberFrom(r[6], where);
    c.psnr = numberFrom(r[7], where);
    c.failingPixels = countFrom(r[8], where, "failing_pixels", kMaxPixels);
    c.warningPixels = countFrom(r[10], where, "warning_pixels", kMaxPixels);
    if (!r[11].empty()) c.coveredOnlyInA = countFrom(r[11], where, "only_first", kMaxPixels);
    if (!r[12].empty()) c.coveredOnlyInB = countFrom(r[12], where, "only_second", kMaxPixels);
    return c;
}

// One record of results.csv as a row, checked.
ResultRow rowFrom(const std::vector<std::string>& r, const std::string& where) {
    if (r.size() != kColumns.size())
        throw Error("{}: {} fields, not {}", where, r.size(), kColumns.size());
    ResultRow row;
    row.name = r[0];
    row.status = r[1];
    if (std::find(std::begin(kStatuses), std::end(kStatuses), row.status) == std::end(kStatuses))
        throw Error("{}: '{}' is not a status", where, excerpt(row.status));
    row.expected = r[2];
    if (!r[3].empty()) row.comparison = comparisonFrom(r, where);
    row.seconds = numberFrom(r[13], where);
    if (!(row.seconds >= 0.0 && row.seconds < 1e9))
        throw Error("{}: duration_s {} is not a duration", where, r[13]);
    row.detail = r[14];
    row.heatmap = r[15];
    row.driver = r[21];
    return row;
}

// A record's provenance columns.
Provenance provenanceFrom(const std::vector<std::string>& r) {
    return {.version = r[16],
            .commit = r[17],
            .date = r[18],
            .commandLine = r[19],
            .machine = r[20],
            .drivers = {}};
}

bool sameProvenance(const Provenance& a, const Provenance& b) {
    return a.version == b.version && a.commit == b.commit && a.date == b.date &&
           a.commandLine == b.commandLine && a.machine == b.machine;
}

} // namespace

ResultsFile parseResults(std::string_view text, const std::string& what) {
    ResultsFile results;
    CsvReader reader(text, kColumns.size(), what);
    if (!reader.next() || reader.fields() != kColumns)
        throw Error("{}: not a suite's results file (its first line is not results.csv's header)",
                    what);
    results.completeBytes = reader.completeBytes();
    // A last record without its line break was cut short: it is not a result.
    while (reader.next() && reader.complete()) {
        const std::vector<std::string>& r = reader.fields();
        ResultRow row = rowFrom(r, reader.where());
        const Provenance p = provenanceFrom(r);
        // Rows of one run share one provenance.
        if (!results.provenance.empty() && sameProvenance(*results.provenance.back(), p))
            results.provenance.push_back(results.provenance.back());
        else
            results.provenance.push_back(std::make_shared<const Provenance>(p));
        results.rows.push_back(std::move(row));
        results.completeBytes = reader.completeBytes();
    }
    return results;
}

RunCounts countRows(const std::vector<ResultRow>& rows) {
    RunCounts counts;
    for (const ResultRow& row : rows) {
        ++counts.byStatus[row.status];
        ++counts.total;
        if (failsTheRun(row.status)) ++counts.failing;
    }
    return counts;
}

std::string countsText(const RunCounts& counts) {
    std::string text;
    for (const char* status : kStatuses) {
        const auto it = counts.byStatus.find(status);
        if (it == counts.byStatus.end()) continue;
        text += fmt::format("{}{} {}", text.empty() ? "" : ", ", it->second, status);
    }
    return text.empty() ? "nothing run" : text;
}

namespace {

// A row of report.json's "failures".
json failureJson(const ResultRow& row) {
    return {{"case", row.name},
            {"status", row.status},
            {"expected", row.expected},
            {"max_error", row.comparison ? json(row.comparison->maxError) : json(nullptr)},
            {"detail", row.detail},
            {"heatmap", row.heatmap}};
}

} // namespace

json reportJson(const RunReport& report, const std::vector<ResultRow>& rows) {
    const RunCounts counts = countRows(rows);
    json failures = json::array();
    for (const ResultRow& row : rows)
        if (failsTheRun(row.status)) failures.push_back(failureJson(row));
    return {{"suite",
             {{"name", report.suiteName},
              {"file", report.suiteFile},
              {"hash", report.suiteHash},
              {"cases", report.suiteCases}}},
            {"shard", report.shard},
            {"cases", report.cases},
            {"complete", report.complete},
            {"results", counts.total},
            {"statuses", counts.byStatus},
            {"failing", counts.failing},
            {"seconds", report.seconds},
            {"jobs", report.jobs},
            {"merged_shards", report.mergedShards},
            {"workers_started", report.workersStarted},
            {"worker_start_seconds", report.workerStartSeconds},
            {"failures", failures},
            {"provenance", provenanceJson(report.provenance)}};
}

std::string markdownCell(std::string_view text) {
    std::string cell = printable(text);
    for (std::size_t i = 0; (i = cell.find('|', i)) != std::string::npos; i += 2)
        cell.replace(i, 1, "\\|");
    return cell;
}

std::string reportMarkdown(const RunReport& report, const std::vector<ResultRow>& rows) {
    const RunCounts counts = countRows(rows);
    const Provenance& p = report.provenance;
    std::string md =
        fmt::format("# Suite {}: {}\n\n", report.suiteName,
                    counts.failing == 0 ? "no unexpected result"
                                        : fmt::format("{} unexpected", counts.failing));
    if (report.mergedShards > 0)
        md += fmt::format("`{}` merged {} shards: {} of {} cases ({}); the longest shard took "
                          "{:.1f} s, with {} workers in all.\n\n",
                          p.commandLine, report.mergedShards, counts.total, report.cases,
                          countsText(counts), report.seconds, report.jobs);
    else
        md += fmt::format(
            "`{}` ran {} of {} cases{} ({}) in {:.1f} s with {} workers{}.\n\n", p.commandLine,
            counts.total, report.cases,
            report.shard == "1/1"
                ? ""
                : fmt::format(" (shard {} of the suite's {})", report.shard, report.suiteCases),
            countsText(counts), report.seconds, report.jobs,
            report.complete ? "" : "; it was stopped before the end (`--resume` continues)");
    md += fmt::format("shadelab {} (commit {}), {}, on {}.\n\n", p.version,
                      p.commit.empty() ? "unknown" : p.commit, p.date, p.machine);
    for (const auto& [backend, driver] : p.drivers)
        md += fmt::format("- {}: {}\n", backend, driver);
    md += fmt::format("\nSuite file `{}`, case list hash `{}`.\n", report.suiteFile,
                      report.suiteHash);
    if (counts.failing > 0) {
        md += "\n| case | status | expected | max error | detail | heat map "
              "|\n|---|---|---|---|---|---|\n";
        for (const ResultRow& row : rows) {
            if (!failsTheRun(row.status)) continue;
            const std::string detail = markdownCell(row.detail);
            md += fmt::format(
                "| `{}` | {} | {} | {} | {} | {} |\n", row.name, row.status, row.expected,
                row.comparison ? fmt::format("{} / 255", row.comparison->maxError) : "", detail,
                row.heatmap.empty() ? "" : fmt::format("[png]({})", row.heatmap));
        }
    }
    return md;
}

} // namespace shadelab::suite
