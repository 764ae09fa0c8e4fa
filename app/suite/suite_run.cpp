#include "suite/suite_run.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>

#include <fmt/format.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/files.h"
#include "core/inside.h"
#include "core/process_info.h"
#include "core/text.h"
#include "suite/expectations.h"
#include "suite/results.h"
#include "suite/run_record.h"
#include "suite/suite_file.h"
#include "suite/worker_pool.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The signal handler's pipe: a stop is a byte the worker pool's poll() sees.
int stopPipe[2] = {-1, -1};
volatile sig_atomic_t stopSignal = 0;

void onStopSignal(int signal) {
    stopSignal = signal;
    const char byte = 1;
    [[maybe_unused]] const ssize_t n = ::write(stopPipe[1], &byte, 1);
}

// Ends the process by the stop signal that came, as a shell expects of a stopped child (the
// value returned only where the signal's default action is not to end it).
int endBySignal() {
    const int signal = stopSignal;
    stopSignal = 0;
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return 128 + signal;
}

class StopSignals {
public:
    StopSignals() {
        if (::pipe2(stopPipe, O_CLOEXEC | O_NONBLOCK) != 0)
            throw Error("suite run: cannot make a pipe: {}", std::strerror(errno));
        struct sigaction action {};
        action.sa_handler = onStopSignal;
        sigemptyset(&action.sa_mask);
        for (int i = 0; i < 3; ++i)
            ::sigaction(kSignals[i], &action, &previous_[i]);
        struct sigaction ignore {};
        ignore.sa_handler = SIG_IGN;
        ::sigaction(SIGPIPE, &ignore, &previousPipe_); // a dead worker's pipe is an error to handle
    }
    ~StopSignals() {
        for (int i = 0; i < 3; ++i)
            ::sigaction(kSignals[i], &previous_[i], nullptr);
        ::sigaction(SIGPIPE, &previousPipe_, nullptr);
        ::close(stopPipe[0]), ::close(stopPipe[1]);
        stopPipe[0] = stopPipe[1] = -1;
    }
    int fd() const { return stopPipe[0]; }

private:
    static constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGHUP};
    struct sigaction previous_[3]{};
    struct sigaction previousPipe_ {};
};

// A file the run appends a line to per case, each line flushed to the disk before the next
// case is recorded: a stop at any moment leaves whole lines. Lines that cost nothing to redo
// (a skipped case's) wait for the next flush (flush()), so that a suite of a million skips is
// not a million syncs. The file is FOLDER/NAME, never a symbolic link's target: a link there
// is removed before a new file is made, and an existing file is opened with O_NOFOLLOW.
class AppendFile {
public:
    AppendFile(const fs::path& folder, const std::string& name, bool truncateTo, std::size_t length)
        : path_(folder / name) {
        if (!truncateTo) removeLinkInside(folder, name);
        fd_ =
            ::open(path_.c_str(),
                   O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | (truncateTo ? 0 : O_TRUNC), 0644);
        if (fd_ < 0)
            throw Error("{}: cannot write: {}", path_.string(),
                        errno == ELOOP ? "it is a symbolic link" : std::strerror(errno));
        if (truncateTo && ::ftruncate(fd_, static_cast<off_t>(length)) != 0)
            throw Error("{}: cannot cut its unfinished last line: {}", path_.string(),
                        std::strerror(errno));
        if (::lseek(fd_, 0, SEEK_END) < 0)
            throw Error("{}: cannot seek: {}", path_.string(), std::strerror(errno));
    }
    ~AppendFile() { ::close(fd_); }
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;

    void append(const std::string& line) {
        pending_ += line;
        flush();
    }
    // Kept until the next flush, or until enough waits to be worth a write.
    void appendLater(const std::string& line) {
        pending_ += line;
        if (pending_.size() >= (1u << 20)) flush();
    }
    void flush() {
        if (pending_.empty()) return;
        if (const int error = writeAll(fd_, pending_.data(), pending_.size()); error != 0)
            throw Error("{}: cannot write: {}", path_.string(), std::strerror(error));
        pending_.clear();
        if (::fdatasync(fd_) != 0)
            throw Error("{}: cannot flush to disk: {}", path_.string(), std::strerror(errno));
    }

private:
    fs::path path_;
    int fd_ = -1;
    std::string pending_;
};

// "egl: OpenGL ES 3.2 Mesa ..." -> {"egl", "OpenGL ES 3.2 Mesa ..."}.
std::pair<std::string, std::string> splitDriver(const std::string& driver) {
    const auto colon = driver.find(": ");
    if (colon == std::string::npos) return {driver, driver};
    return {driver.substr(0, colon), driver.substr(colon + 2)};
}

} // namespace

int runSuite(const RunOptions& options, std::ostream& out, std::ostream& err) {
    const auto start = std::chrono::steady_clock::now();
    const Suite suite = loadSuite(options.suiteFile);
    const Expectations expectations =
        loadExpectations(options.baseline, options.skips, options.flakes);
    const fs::path dir = options.out;
    const fs::path resultsPath = dir / "results.csv", failuresPath = dir / "failures.csv";
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw Error("--out {}: is not a folder", dir.string());

    // The cases this run takes: all, or its shard's.
    const Shard shard = options.shard.value_or(Shard{});
    std::vector<std::size_t> selection;
    if (options.durations) {
        if (!options.shard)
            throw Error("--durations {}: it splits shards: give --shard K/N too",
                        options.durations->string());
        std::map<std::string, double> durations;
        for (const ResultRow& row : readResults(*options.durations).rows)
            if (row.status != "skip") durations[row.name] = row.seconds;
        selection = shardByDuration(suite.cases, durations, shard);
    } else {
        selection = shardByHash(suite.cases.size(), shard);
    }
    const std::string split = options.durations ? "durations" : "hash";
    std::vector<bool> selected(suite.cases.size(), false);
    for (const std::size_t i : selection)
        selected[i] = true;

    // What an earlier run of this folder recorded (--resume), in the suite's order.
    std::map<std::string, std::size_t> indexOf;
    for (std::size_t i = 0; i < suite.cases.size(); ++i)
        indexOf[suite.cases[i].name] = i;
    // Each case's row and the provenance it was recorded with (this run's, or an earlier part's).
    std::vector<std::optional<std::pair<ResultRow, std::shared_ptr<const Provenance>>>> recorded(
        suite.cases.size());
    std::size_t keptBytes = 0;
    // A link counts as there (fs::exists would follow it, and a dangling one would be written
    // through).
    const bool there = fs::exists(fs::symlink_status(resultsPath, ec));
    const bool resuming = options.resume && there;
    if (!options.resume && there)
        throw Error(
            "--out {}: holds the results of a run; --resume continues it, or pick another folder",
            dir.string());
    if (resuming) {
        if (entryInside(dir, "run.json", "--resume " + dir.string()) == EntryKind::Missing)
            throw Error("--resume: {}: no run.json, which tells --resume what ran", dir.string());
        const RunRecord run = readRunRecord(dir);
        if (run.hash != suite.hash)
            throw Error("--resume: {} ran another suite (case list hash {}, this one's {})",
                        dir.string(), excerpt(run.hash), suite.hash);
        if (run.shard != shard || run.split != split)
            throw Error("--resume: {} ran shard {} (split by {}), not shard {} (split by {})",
                        dir.string(), run.shard.text(), run.split, shard.text(), split);
        if (run.indices != selection)
            throw Error(
                "--resume: {} ran shard {} with other cases: its --durations file was another",
                dir.string(), shard.text());
        ResultsFile earlier = readResults(dir, "results.csv");
        keptBytes = earlier.completeBytes;
        for (std::size_t i = 0; i < earlier.rows.size(); ++i) {
            const auto it = indexOf.find(earlier.rows[i].name);
            if (it == indexOf.end() || !selected[it->second])
                throw Error("--resume: {}: case {} is not in the suite{}",
                            (dir / "results.csv").string(), excerpt(earlier.rows[i].name),
                            shard.count > 1 ? " shard " + shard.text() : "");
            if (!recorded[it->second])
                recorded[it->second] = std::pair{earlier.rows[i], earlier.provenance[i]};
        }
    }
    fs::create_directories(dir, ec);
    if (ec) throw Error("--out {}: cannot make the folder: {}", dir.string(), ec.message());
    // What suite merge checks a shard by: the suite (its hash and size), the shard and how it was
    // cut, and the cases it holds (their places in the suite, and names).
    RunRecord run{.suiteFile = suite.file.string(),
                  .name = suite.name,
                  .hash = suite.hash,
                  .cases = suite.cases.size(),
                  .shard = shard,
                  .split = split,
                  .indices = selection,
                  .names = {}};
    for (const std::size_t i : selection)
        run.names.push_back(suite.cases[i].name);
    writeFileInside(dir, "run.json", toJson(run).dump(2) + "\n");

    Provenance provenance =
        startProvenance(); // the report's: the drivers are added as cases report them
    const auto rowProvenance =
        std::make_shared<const Provenance>(provenance); // the rows' (no drivers)
    AppendFile results(dir, "results.csv", resuming, keptBytes);
    if (!resuming) results.append(resultsHeader());
    AppendFile failures(dir, "failures.csv", false,
                        0); // rewritten: the kept rows' failures, then new ones
    failures.append(resultsHeader());
    for (const auto& entry : recorded)
        if (entry && failsTheRun(entry->first.status))
            failures.append(resultLine(entry->first, *entry->second));

    const auto record = [&](std::size_t index, ResultRow row) {
        const std::string line = resultLine(row, provenance);
        // A skip is decided again by a resumed run: it need not reach the disk before the next
        // case.
        if (row.status == "skip")
            results.appendLater(line);
        else
            results.append(line);
        if (failsTheRun(row.status)) {
            failures.append(line);
            err << fmt::format("suite: {} {}{}\n", row.status, row.name,
                               row.detail.empty() ? "" : ": " + row.detail);
        }
        recorded[index] = std::pair{std::move(row), rowProvenance};
    };

    std::vector<CaseRequest> requests;
    std::vector<std::size_t> requestCase;
    for (std::size_t i = 0; i < suite.cases.size(); ++i) {
        if (recorded[i] || !selected[i]) continue;
        const SuiteCase& c = suite.cases[i];
        if (expectations.skipped(c.name)) {
            record(i, {.name = c.name,
                       .status = "skip",
                       .expected = expectations.expected(c.name),
                       .comparison = {},
                       .seconds = 0.0,
                       .detail = "",
                       .heatmap = "",
                       .driver = ""});
            continue;
        }
        requests.push_back({.suiteCase = c,
                            .folder = dir.string(),
                            .heatmap = "heatmaps/" + c.name + ".png",
                            .goldenFolder = suite.goldens.string(),
                            .golden = c.againstGolden() ? c.name + ".png" : "",
                            .updateGolden = options.updateGoldens && c.againstGolden()});
        requestCase.push_back(i);
    }

    // The workers start the GPU backends the cases draw with before their first case.
    std::vector<std::string> backends;
    for (const CaseRequest& request : requests)
        for (const std::string& name : {request.suiteCase.backend, request.suiteCase.against})
            if (name != kAgainstGolden &&
                std::find(backends.begin(), backends.end(), name) == backends.end())
                backends.push_back(name);
    std::vector<std::string> workerCommand = options.workerCommand;
    if (!backends.empty()) {
        std::string list;
        for (const std::string& name : backends)
            list += (list.empty() ? "" : ",") + name;
        workerCommand.insert(workerCommand.end(), {"--backends", list});
    }

    bool stopped = false;
    int workers = 0, started = 0;
    double startSeconds = 0.0;
    {
        StopSignals signals;
        WorkerPool pool(workerCommand,
                        std::min<int>(options.jobs,
                                      static_cast<int>(std::max<std::size_t>(1, requests.size()))),
                        options.timeoutSeconds);
        pool.run(
            requests,
            [&](std::size_t r, WorkerResult result) {
                const std::size_t index = requestCase[r];
                const CaseOutcome& o = result.outcome;
                ResultRow row{.name = o.name,
                              .status = expectations.statusOf(o.name, o.status),
                              .expected = expectations.expected(o.name),
                              .comparison = o.comparison,
                              .seconds = o.seconds,
                              .detail = o.detail,
                              .heatmap = "",
                              .driver = o.driver};
                const std::string& heatmap = requests[r].heatmap;
                if (o.status == "fail" &&
                    entryInside(dir, heatmap, heatmap) == EntryKind::RegularFile)
                    row.heatmap = heatmap;
                if ((o.status == "crash" || o.status == "timeout") && !result.log.empty()) {
                    const std::string log = "logs/" + requests[r].suiteCase.name + ".log";
                    writeFileInside(dir, log, result.log);
                    row.detail += fmt::format(" (log: {})", log);
                }
                if (!o.driver.empty()) provenance.drivers.emplace(splitDriver(o.driver));
                record(index, std::move(row));
            },
            signals.fd());
        stopped = stopSignal != 0;
        workers = requests.empty() ? 0 : pool.size();
        started = pool.workersStarted();
        startSeconds = pool.startSeconds();
        // A worker that fails on its way out (a leak report, a crash in a destructor) is a
        // defect to see, though every case had its answer.
        if (!stopped)
            for (const std::string& problem : pool.finish())
                err << "shadelab: warning: suite run: " << problem << '\n';
    }

    std::vector<ResultRow> rows;
    std::vector<const Provenance*> rowsProvenance;
    std::vector<std::shared_ptr<const Provenance>> keep; // what rowsProvenance points at
    for (auto& entry : recorded)
        if (entry)
            rows.push_back(std::move(entry->first)), keep.push_back(std::move(entry->second)),
                rowsProvenance.push_back(keep.back().get());
    recorded = {}; // (its memory back before the final files are built)
    RunReport report{
        .suiteName = suite.name,
        .suiteFile = suite.file.string(),
        .suiteHash = suite.hash,
        .cases = selection.size(),
        .suiteCases = suite.cases.size(),
        .shard = shard.text(),
        .seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
        .jobs = workers,
        .workersStarted = started,
        .workerStartSeconds = startSeconds,
        .complete = !stopped,
        .provenance = provenance};
    results.flush();
    FileSet files;
    if (!stopped) {
        // The whole run in the suite's order (it was appended in the order cases ended); a
        // stopped run keeps its appended lines for --resume.
        const ResultsText text = resultsText(rows, rowsProvenance);
        files.stageInside(dir, "results.csv", text.results);
        files.stageInside(dir, "failures.csv", text.failures);
    }
    files.stageInside(dir, "report.json", reportJson(report, rows).dump(2) + "\n");
    files.stageInside(dir, "report.md", reportMarkdown(report, rows));
    files.commit();
    const RunCounts counts = countRows(rows);
    if (stopped) {
        // The command as typed, so that the rest runs with the same expectations and workers.
        const std::string again = provenance.commandLine.empty()
                                      ? fmt::format("shadelab suite run {} --out {}",
                                                    options.suiteFile.string(), dir.string())
                                      : provenance.commandLine;
        err << fmt::format(
            "shadelab: suite run stopped by SIG{} after {} of {} cases; `{}{}` continues\n",
            ::sigabbrev_np(stopSignal), rows.size(), selection.size(), again,
            options.resume ? "" : " --resume");
        err.flush();
        return endBySignal();
    }
    out << fmt::format("suite {}{}: {} in {:.1f} s ({} worker{}); {}\n", suite.name,
                       shard.count > 1 ? fmt::format(" shard {}: {} of {} cases", shard.text(),
                                                     selection.size(), suite.cases.size())
                                       : fmt::format(": {} case{}", selection.size(),
                                                     selection.size() == 1 ? "" : "s"),
                       countsText(counts), report.seconds, workers, workers == 1 ? "" : "s",
                       counts.failing == 0 ? "nothing unexpected"
                                           : fmt::format("{} unexpected, in {}", counts.failing,
                                                         failuresPath.string()));
    out.flush();
    // A stop that came while the last workers ended: every case has its result and the files
    // say so, but the process still ends by the signal, as it was told to.
    if (stopSignal != 0) return endBySignal();
    return counts.failing == 0 ? 0 : 1;
}

} // namespace shadelab::suite
