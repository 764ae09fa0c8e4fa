#include "suite/suite_run.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/inside.h"
#include "core/process_info.h"
#include "core/text.h"
#include "suite/append_file.h"
#include "suite/attachments.h"
#include "suite/expectations.h"
#include "suite/junit.h"
#include "suite/report_html.h"
#include "suite/results.h"
#include "suite/run_record.h"
#include "suite/stop_signals.h"
#include "suite/suite_file.h"
#include "suite/worker_pool.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;

// "egl: OpenGL ES 3.2 Mesa ..." -> {"egl", "OpenGL ES 3.2 Mesa ..."}.
std::pair<std::string, std::string> splitDriver(const std::string& driver) {
    const auto colon = driver.find(": ");
    if (colon == std::string::npos) return {driver, driver};
    return {driver.substr(0, colon), driver.substr(colon + 2)};
}

// The cases this run takes: all, or its shard's.
struct Selection {
    std::vector<std::size_t> indices; // places in the suite, ascending
    std::string split;                // how the shard was cut: "hash" or "durations"
    std::vector<bool> selected;       // by place in the suite
};

Selection selectCases(const Suite& suite, const RunOptions& options, const Shard& shard) {
    Selection s;
    if (options.durations) {
        if (!options.shard)
            throw Error("--durations {}: it splits shards: give --shard K/N too",
                        options.durations->string());
        std::map<std::string, double> durations;
        for (const ResultRow& row : readResults(*options.durations).rows)
            if (row.status != "skip") durations[row.name] = row.seconds;
        s.indices = shardByDuration(suite.cases, durations, shard);
    } else {
        s.indices = shardByHash(suite.cases.size(), shard);
    }
    s.split = options.durations ? "durations" : "hash";
    s.selected.assign(suite.cases.size(), false);
    for (const std::size_t i : s.indices)
        s.selected[i] = true;
    return s;
}

// Each case's row and the provenance it was recorded with (this run's, or an earlier part's),
// by place in the suite.
using Recorded =
    std::vector<std::optional<std::pair<ResultRow, std::shared_ptr<const Provenance>>>>;

// What an earlier run of this folder recorded (--resume), in the suite's order.
struct EarlierRun {
    bool resuming = false;
    Recorded recorded;
    std::size_t keptBytes = 0; // results.csv's complete lines
};

EarlierRun readEarlierRun(const Suite& suite, const RunOptions& options, const Shard& shard,
                          const Selection& selection) {
    const fs::path& dir = options.out;
    EarlierRun earlier;
    earlier.recorded.resize(suite.cases.size());
    std::map<std::string, std::size_t> indexOf;
    for (std::size_t i = 0; i < suite.cases.size(); ++i)
        indexOf[suite.cases[i].name] = i;
    // A link counts as there (fs::exists would follow it, and a dangling one would be written
    // through).
    std::error_code ec;
    const bool there = fs::exists(fs::symlink_status(dir / "results.csv", ec));
    earlier.resuming = options.resume && there;
    if (!options.resume && there)
        throw Error(
            "--out {}: holds the results of a run; --resume continues it, or pick another folder",
            dir.string());
    if (!earlier.resuming) return earlier;
    if (entryInside(dir, "run.json", "--resume " + dir.string()) == EntryKind::Missing)
        throw Error("--resume: {}: no run.json, which tells --resume what ran", dir.string());
    const RunRecord run = readRunRecord(dir);
    if (run.hash != suite.hash)
        throw Error("--resume: {} ran another suite (case list hash {}, this one's {})",
                    dir.string(), excerpt(run.hash), suite.hash);
    if (run.shard != shard || run.split != selection.split)
        throw Error("--resume: {} ran shard {} (split by {}), not shard {} (split by {})",
                    dir.string(), run.shard.text(), run.split, shard.text(), selection.split);
    if (run.indices != selection.indices)
        throw Error("--resume: {} ran shard {} with other cases: its --durations file was another",
                    dir.string(), shard.text());
    ResultsFile results = readResults(dir, "results.csv");
    earlier.keptBytes = results.completeBytes;
    for (std::size_t i = 0; i < results.rows.size(); ++i) {
        const auto it = indexOf.find(results.rows[i].name);
        if (it == indexOf.end() || !selection.selected[it->second])
            throw Error("--resume: {}: case {} is not in the suite{}",
                        (dir / "results.csv").string(), excerpt(results.rows[i].name),
                        shard.count > 1 ? " shard " + shard.text() : "");
        if (!earlier.recorded[it->second])
            earlier.recorded[it->second] = std::pair{results.rows[i], results.provenance[i]};
    }
    return earlier;
}

// What suite merge checks a shard by: the suite (its hash and size), the shard and how it was
// cut, and the cases it holds (their places in the suite, and names).
void writeRunRecord(const fs::path& dir, const Suite& suite, const Shard& shard,
                    const Selection& selection) {
    RunRecord run{.suiteFile = suite.file.string(),
                  .name = suite.name,
                  .hash = suite.hash,
                  .cases = suite.cases.size(),
                  .shard = shard,
                  .split = selection.split,
                  .indices = selection.indices,
                  .names = {}};
    for (const std::size_t i : selection.indices)
        run.names.push_back(suite.cases[i].name);
    writeFileInside(dir, "run.json", toJson(run).dump(2) + "\n");
}

// The rows of a run, in the suite's order, each with its provenance.
struct FinalRows {
    std::vector<ResultRow> rows;
    std::vector<const Provenance*> provenance;
    std::vector<std::shared_ptr<const Provenance>> keep; // what provenance points at
};

// Records each case as it ends: its line appended to results.csv (and to failures.csv, and
// said on stderr, when it fails the run), its row kept for the final files.
class Recorder {
public:
    Recorder(const fs::path& dir, EarlierRun earlier, const Provenance& provenance,
             std::ostream& err)
        : recorded_(std::move(earlier.recorded)),
          rowProvenance_(std::make_shared<const Provenance>(provenance)), // the rows' (no drivers)
          results_(dir, "results.csv", earlier.resuming, earlier.keptBytes),
          failures_(dir, "failures.csv", false,
                    0), // rewritten: the kept rows' failures, then new ones
          err_(err) {
        if (!earlier.resuming) results_.append(resultsHeader());
        failures_.append(resultsHeader());
        for (const auto& entry : recorded_)
            if (entry && failsTheRun(entry->first.status))
                failures_.append(resultLine(entry->first, *entry->second));
    }

    bool has(std::size_t index) const { return recorded_[index].has_value(); }

    void record(std::size_t index, ResultRow row) {
        const std::string line = resultLine(row, *rowProvenance_);
        // A skip is decided again by a resumed run: it need not reach the disk before the next
        // case.
        if (row.status == "skip")
            results_.appendLater(line);
        else
            results_.append(line);
        if (failsTheRun(row.status)) {
            failures_.append(line);
            err_ << fmt::format("suite: {} {}{}\n", row.status, row.name,
                                row.detail.empty() ? "" : ": " + row.detail);
        }
        recorded_[index] = std::pair{std::move(row), rowProvenance_};
    }

    // The rows recorded, moved out (their memory back before the final files are built).
    FinalRows takeRows() {
        FinalRows rows;
        for (auto& entry : recorded_)
            if (entry)
                rows.rows.push_back(std::move(entry->first)),
                    rows.keep.push_back(std::move(entry->second)),
                    rows.provenance.push_back(rows.keep.back().get());
        recorded_ = {};
        return rows;
    }

    void flush() { results_.flush(); }

private:
    Recorded recorded_;
    std::shared_ptr<const Provenance> rowProvenance_;
    AppendFile results_, failures_;
    std::ostream& err_;
};

// The cases the workers are to run (each request's place in the suite beside it); the skipped
// ones are recorded here, the ones an earlier part recorded left out.
struct Requests {
    std::vector<CaseRequest> requests;
    std::vector<std::size_t> caseOf;
};

Requests queueCases(const Suite& suite, const Selection& selection,
                    const Expectations& expectations, const RunOptions& options,
                    Recorder& recorder) {
    Requests queued;
    for (std::size_t i = 0; i < suite.cases.size(); ++i) {
        if (recorder.has(i) || !selection.selected[i]) continue;
        const SuiteCase& c = suite.cases[i];
        if (expectations.skipped(c.name)) {
            recorder.record(i, {.name = c.name,
                                .status = "skip",
                                .expected = expectations.expected(c.name),
                                .comparison = {},
                                .seconds = 0.0,
                                .detail = "",
                                .heatmap = "",
                                .driver = ""});
            continue;
        }
        queued.requests.push_back({.suiteCase = c,
                                   .folder = options.out.string(),
                                   .heatmap = heatmapFile(c.name),
                                   .goldenFolder = suite.goldens.string(),
                                   .golden = c.againstGolden() ? c.name + ".png" : "",
                                   .updateGolden = options.updateGoldens && c.againstGolden()});
        queued.caseOf.push_back(i);
    }
    return queued;
}

// A worker's result as the run's row: the expectations applied, the heat map it wrote, and the
// log of a crashed or timed-out worker written beside it.
ResultRow rowOf(const WorkerResult& result, const CaseRequest& request,
                const Expectations& expectations, const fs::path& dir) {
    const CaseOutcome& o = result.outcome;
    ResultRow row{.name = o.name,
                  .status = expectations.statusOf(o.name, o.status),
                  .expected = expectations.expected(o.name),
                  .comparison = o.comparison,
                  .seconds = o.seconds,
                  .detail = o.detail,
                  .heatmap = "",
                  .driver = o.driver};
    const std::string& heatmap = request.heatmap;
    if (o.status == "fail" && entryInside(dir, heatmap, heatmap) == EntryKind::RegularFile)
        row.heatmap = heatmap;
    if ((o.status == "crash" || o.status == "timeout") && !result.log.empty()) {
        const std::string log = logFile(request.suiteCase.name);
        writeFileInside(dir, log, result.log);
        row.detail += logNote(log);
    }
    return row;
}

// How the workers' part of the run went.
struct WorkersRun {
    bool stopped = false;
    int workers = 0, started = 0;
    double startSeconds = 0.0;
};

// A failure the run would count that --reruns runs again: fail, crash or timeout.
bool rerunnable(const WorkerResult& result, const ResultRow& row, const RunOptions& options) {
    const std::string& raw = result.outcome.status;
    return options.reruns > 0 && failsTheRun(row.status) &&
           (raw == "fail" || raw == "crash" || raw == "timeout");
}

// A failure held back for --reruns: its request and its first run's row.
struct HeldFailure {
    std::size_t request;
    ResultRow row;
    bool passed = false;
};

// Reruns the held failures, up to --reruns rounds, each round's cases over the workers at once
// and each case in a fresh worker: a rerun that passes makes its case a flake, and later rounds
// take only the ones still failing. Each row's detail says how many of its runs failed. False
// when a stop signal came first (then none of them is recorded: --resume runs them again).
bool rerunFailures(const std::vector<CaseRequest>& requests, std::vector<HeldFailure>& failed,
                   const Expectations& expectations, const RunOptions& options, int stopFd) {
    for (int attempt = 1; attempt <= options.reruns; ++attempt) {
        std::vector<HeldFailure*> pending;
        std::vector<CaseRequest> again;
        for (HeldFailure& f : failed)
            if (!f.passed) {
                pending.push_back(&f);
                again.push_back(requests[f.request]);
                again.back().attempt = attempt;
                again.back().heatmap = ""; // the first failure's heat map is the one kept
            }
        if (again.empty()) break;
        WorkerPool fresh(workerCommandFor(options.workerCommand, again),
                         std::min<int>(options.jobs, static_cast<int>(again.size())),
                         options.timeoutSeconds, true);
        fresh.run(
            again,
            [&](std::size_t i, WorkerResult r) {
                HeldFailure& f = *pending[i];
                if (failsTheRun(expectations.statusOf(r.outcome.name, r.outcome.status))) return;
                f.passed = true;
                f.row.status = "flake";
                f.row.detail = fmt::format("flake: {} of {} runs failed, passed on rerun {}; "
                                           "first: {}",
                                           attempt, attempt + 1, attempt, f.row.detail);
            },
            stopFd);
        if (stopSignalCaught() != 0) return false;
    }
    for (HeldFailure& f : failed)
        if (!f.passed)
            f.row.detail = fmt::format("{} of {} runs failed: {}", options.reruns + 1,
                                       options.reruns + 1, f.row.detail);
    return true;
}

WorkersRun runWorkers(const Requests& queued, const Expectations& expectations,
                      const RunOptions& options, Recorder& recorder, Provenance& provenance,
                      std::ostream& err) {
    const std::vector<CaseRequest>& requests = queued.requests;
    WorkersRun run;
    StopSignals signals;
    WorkerPool pool(
        workerCommandFor(options.workerCommand, requests),
        std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, requests.size()))),
        options.timeoutSeconds);
    std::vector<HeldFailure> failed; // rerun once every case has had its first run
    pool.run(
        requests,
        [&](std::size_t r, WorkerResult result) {
            ResultRow row = rowOf(result, requests[r], expectations, options.out);
            if (!result.outcome.driver.empty())
                provenance.drivers.emplace(splitDriver(result.outcome.driver));
            if (rerunnable(result, row, options))
                failed.push_back({r, std::move(row)});
            else
                recorder.record(queued.caseOf[r], std::move(row));
        },
        signals.fd());
    // The reruns after every first run: a failure's reruns do not hold up the other cases.
    if (!failed.empty() && stopSignalCaught() == 0 &&
        rerunFailures(requests, failed, expectations, options, signals.fd()))
        for (HeldFailure& f : failed)
            recorder.record(queued.caseOf[f.request], std::move(f.row));
    run.stopped = stopSignalCaught() != 0;
    run.workers = requests.empty() ? 0 : pool.size();
    run.started = pool.workersStarted();
    run.startSeconds = pool.startSeconds();
    // A worker that fails on its way out (a leak report, a crash in a destructor) is a
    // defect to see, though every case had its answer.
    if (!run.stopped)
        for (const std::string& problem : pool.finish())
            err << "shadelab: warning: suite run: " << problem << '\n';
    return run;
}

// report.html's: the failures' pictures as the workers left them in the run's folder, and each
// case's compare command from the suite.
HtmlReportOptions htmlOptions(const Suite& suite, const fs::path& dir) {
    HtmlReportOptions options;
    options.suiteName = suite.name;
    options.suiteFile = suite.file.string();
    options.kept = [dir](const std::string& file) {
        return entryInside(dir, file, (dir / file).string()) == EntryKind::RegularFile;
    };
    // The cases by name, made when a failing case first asks.
    auto byName = std::make_shared<std::map<std::string, const SuiteCase*>>();
    options.compareCommand = [&suite, byName](const std::string& name) {
        if (byName->empty())
            for (const SuiteCase& c : suite.cases)
                byName->emplace(c.name, &c);
        const auto it = byName->find(name);
        if (it == byName->end()) return std::string();
        std::vector<std::string> words = it->second->compareCommand();
        if (words.empty()) return std::string();
        words.insert(words.begin(), "shadelab");
        return shellCommandLine(words);
    };
    return options;
}

// results.csv and failures.csv in the suite's order (they were appended in the order cases
// ended; a stopped run keeps its appended lines for --resume), report.json, report.md,
// junit.xml and report.html.
void writeFinalFiles(const fs::path& dir, bool stopped, const FinalRows& rows,
                     const RunReport& report, const Suite& suite) {
    FileSet files;
    if (!stopped) {
        const ResultsText text = resultsText(rows.rows, rows.provenance);
        files.stageInside(dir, "results.csv", text.results);
        files.stageInside(dir, "failures.csv", text.failures);
    }
    files.stageInside(dir, "report.json", reportJson(report, rows.rows).dump(2) + "\n");
    files.stageInside(dir, "report.md", reportMarkdown(report, rows.rows));
    JunitOptions junit;
    junit.suiteName = report.suiteName;
    files.stageInside(dir, "junit.xml", junitXml(rows.rows, report.provenance, junit));
    files.stageInside(dir, "report.html",
                      htmlReport(rows.rows, report.provenance, htmlOptions(suite, dir)));
    files.commit();
}

// The line a completed run ends with, on stdout.
std::string summaryLine(const Suite& suite, const Shard& shard, const Selection& selection,
                        const RunReport& report, const RunCounts& counts,
                        const fs::path& failuresPath) {
    const std::size_t cases = selection.indices.size();
    return fmt::format("suite {}{}: {} in {:.1f} s ({} worker{}); {}\n", suite.name,
                       shard.count > 1 ? fmt::format(" shard {}: {} of {} cases", shard.text(),
                                                     cases, suite.cases.size())
                                       : fmt::format(": {} case{}", cases, cases == 1 ? "" : "s"),
                       countsText(counts), report.seconds, report.jobs, report.jobs == 1 ? "" : "s",
                       counts.failing == 0 ? "nothing unexpected"
                                           : fmt::format("{} unexpected, in {}", counts.failing,
                                                         failuresPath.string()));
}

} // namespace

int runSuite(const RunOptions& options, std::ostream& out, std::ostream& err) {
    const auto start = std::chrono::steady_clock::now();
    const Suite suite = loadSuite(options.suiteFile);
    const Expectations expectations =
        loadExpectations(options.baseline, options.skips, options.flakes);
    const fs::path dir = options.out;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw Error("--out {}: is not a folder", dir.string());

    const Shard shard = options.shard.value_or(Shard{});
    const Selection selection = selectCases(suite, options, shard);
    EarlierRun earlier = readEarlierRun(suite, options, shard, selection);
    fs::create_directories(dir, ec);
    if (ec) throw Error("--out {}: cannot make the folder: {}", dir.string(), ec.message());
    writeRunRecord(dir, suite, shard, selection);

    // the report's: the drivers are added as cases report them
    Provenance provenance = startProvenance();
    Recorder recorder(dir, std::move(earlier), provenance, err);
    const Requests queued = queueCases(suite, selection, expectations, options, recorder);
    const WorkersRun workers = runWorkers(queued, expectations, options, recorder, provenance, err);

    const FinalRows rows = recorder.takeRows();
    const RunReport report{
        .suiteName = suite.name,
        .suiteFile = suite.file.string(),
        .suiteHash = suite.hash,
        .cases = selection.indices.size(),
        .suiteCases = suite.cases.size(),
        .shard = shard.text(),
        .seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
        .jobs = workers.workers,
        .workersStarted = workers.started,
        .workerStartSeconds = workers.startSeconds,
        .complete = !workers.stopped,
        .provenance = provenance};
    recorder.flush();
    writeFinalFiles(dir, workers.stopped, rows, report, suite);
    if (workers.stopped) {
        // The command as typed, so that the rest runs with the same expectations and workers.
        const std::string again = provenance.commandLine.empty()
                                      ? fmt::format("shadelab suite run {} --out {}",
                                                    options.suiteFile.string(), dir.string())
                                      : provenance.commandLine;
        err << fmt::format(
            "shadelab: suite run stopped by SIG{} after {} of {} cases; `{}{}` continues\n",
            ::sigabbrev_np(stopSignalCaught()), rows.rows.size(), selection.indices.size(), again,
            options.resume ? "" : " --resume");
        err.flush();
        return endBySignal();
    }
    out << summaryLine(suite, shard, selection, report, countRows(rows.rows), dir / "failures.csv");
    out.flush();
    // A stop that came while the last workers ended: every case has its result and the files
    // say so, but the process still ends by the signal, as it was told to.
    if (stopSignalCaught() != 0) return endBySignal();
    return countRows(rows.rows).failing == 0 ? 0 : 1;
}

} // namespace shadelab::suite
