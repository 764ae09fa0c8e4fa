// shadelab suite run|list|merge|junit|report|determinism: pixel-diff runs over a model corpus in
// long-lived workers (app/suite/, docs/suite.md); `suite worker` is the worker, started by `suite
// run` only.
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <iostream>
#include <memory>
#include <thread>

#include "cli/commands.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/inside.h"
#include "core/process_info.h"
#include "suite/case_runner.h"
#include "suite/determinism.h"
#include "suite/junit.h"
#include "suite/merge.h"
#include "suite/report_html.h"
#include "suite/run_record.h"
#include "suite/suite_file.h"
#include "suite/suite_run.h"

namespace shadelab::cli {
namespace {

struct SuiteCommand {
    suite::RunOptions run;
    std::string listSuite;
    bool commands = false;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::optional<std::string> shard;
    std::optional<int> fraction, fractionStart;
    std::vector<std::filesystem::path> mergeRuns;
    std::filesystem::path mergeOut;
    std::vector<std::string> workerBackends;
    suite::DeterminismOptions determinism;
    // suite junit
    std::filesystem::path junitResults, junitOut;
    std::optional<std::size_t> junitLimit;
    std::string junitTemplate, junitName = "shadelab";
    // suite report
    std::filesystem::path reportResults, reportOut;
    std::optional<std::string> reportName;
};

// --shard K/N, or deqp-runner's --fraction N [--fraction-start K] (K defaults to 1).
std::optional<Shard> shardOf(const SuiteCommand& command) {
    if (command.shard && (command.fraction || command.fractionStart))
        throw Error("--shard {}: give --shard or --fraction, not both", *command.shard);
    if (command.shard) return parseShard(*command.shard, "--shard");
    if (command.fractionStart && !command.fraction)
        throw Error("--fraction-start {}: it starts a --fraction: give --fraction N too",
                    *command.fractionStart);
    if (!command.fraction) return std::nullopt;
    const int start = command.fractionStart.value_or(1);
    if (*command.fraction < 1 || *command.fraction > 100'000)
        throw Error("--fraction {}: expected a number of shards, 1 or more", *command.fraction);
    if (start < 1 || start > *command.fraction)
        throw Error("--fraction-start {}: expected 1 to --fraction's {}", start, *command.fraction);
    return Shard{start, *command.fraction};
}

int listCases(const SuiteCommand& command) {
    const suite::Suite suite = suite::loadSuite(command.listSuite);
    for (const suite::SuiteCase& c : suite.cases) {
        if (!command.commands) {
            std::cout << c.name << '\n';
            continue;
        }
        std::vector<std::string> words = c.compareCommand();
        if (words.empty()) {
            std::cout << "# " << c.name
                      << ": against its golden, which no single command compares\n";
            continue;
        }
        words.insert(words.begin(), "shadelab");
        std::cout << shellCommandLine(words) << '\n';
    }
    return kExitOk;
}

// The worker: requests on stdin, outcomes on the descriptor stdout was. Its own stdout then
// goes to stderr, so that nothing a library prints can break the protocol.
int runWorker(const std::vector<std::string>& backends) {
    // A worker ends with its runner, even one killed by SIGKILL (which cannot stop it itself).
    const pid_t runner = ::getppid();
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != runner) return kExitError; // the runner went before the line above
    const int protocol = ::dup(1);
    if (protocol < 0 || ::dup2(2, 1) < 0) throw Error("suite worker: cannot set up its output");
    return suite::runWorker(std::cin, protocol, backends);
}

// suite run: its options.
CLI::App* addRunCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* run =
        suite.add_subcommand("run", "run a suite's cases; writes results.csv, failures.csv, "
                                    "heat maps and a report into --out");
    run->add_option("SUITE", command.run.suiteFile, "the suite file (.toml or .json)")
        ->type_name("FILE")
        ->required();
    run->add_option("--out", command.run.out, "the folder of the results")
        ->type_name("DIR")
        ->required();
    run->add_option("--baseline", command.run.baseline,
                    "known failures, 'case,status' lines (a previous run's failures.csv)")
        ->type_name("FILE");
    run->add_option("--skips", command.run.skips,
                    "regular expressions of cases not to run, one per line")
        ->type_name("FILE");
    run->add_option("--flakes", command.run.flakes,
                    "regular expressions of cases whose failure is a flake, not a failure")
        ->type_name("FILE");
    run->add_option("--reruns", command.run.reruns,
                    "run a case whose failure fails the run again, up to N times, each in a "
                    "fresh worker: one that then passes is a flake (deqp-runner's way)")
        ->type_name("N")
        ->capture_default_str();
    run->add_option("--jobs,-j", command.jobs,
                    "worker processes (default: one per hardware thread)")
        ->type_name("N");
    run->add_option(
           "--timeout", command.run.timeoutSeconds,
           "seconds a case may take before its worker is killed and it is recorded as timeout")
        ->type_name("SECONDS")
        ->capture_default_str();
    run->add_flag("--resume", command.run.resume,
                  "continue the run recorded in --out where it stopped");
    run->add_option("--shard", command.shard,
                    "run only shard K of N (1-based): every Nth case of the suite shuffled with a "
                    "fixed seed, from the Kth")
        ->type_name("K/N");
    run->add_option("--fraction", command.fraction,
                    "deqp-runner's name: --fraction N --fraction-start K is --shard K/N")
        ->type_name("N");
    run->add_option("--fraction-start", command.fractionStart,
                    "with --fraction: the shard, from 1 (default 1)")
        ->type_name("K");
    run->add_option("--durations", command.run.durations,
                    "cut the shards by an earlier run's results.csv: longest cases first to the "
                    "least loaded shard")
        ->type_name("FILE");
    run->add_flag("--update-goldens", command.run.updateGoldens,
                  "draw the cases compared against goldens and store their images as the goldens");
    return run;
}

CLI::App* addListCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* list = suite.add_subcommand("list", "print a suite's cases, one name per line");
    list->add_option("SUITE", command.listSuite, "the suite file (.toml or .json)")
        ->type_name("FILE")
        ->required();
    list->add_flag("--commands", command.commands,
                   "print each case as the shadelab compare command it runs");
    return list;
}

CLI::App* addMergeCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* merge = suite.add_subcommand(
        "merge", "merge the shards of one suite, run in folders of their own, into one run");
    merge->add_option("RUN", command.mergeRuns, "a shard's --out folder")
        ->type_name("DIR")
        ->required()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    merge->add_option("--out", command.mergeOut, "the folder of the merged results")
        ->type_name("DIR")
        ->required();
    return merge;
}

CLI::App* addJunitCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* junit = suite.add_subcommand(
        "junit", "write a results.csv or failures.csv as JUnit XML, the report CI systems show");
    junit->add_option("RESULTS", command.junitResults, "a run's results.csv or failures.csv")
        ->type_name("FILE")
        ->required();
    junit->add_option("--output,-o", command.junitOut, "the JUnit XML file to write")
        ->type_name("FILE")
        ->required();
    junit
        ->add_option("--limit", command.junitLimit,
                     "list at most N failing cases (deqp-runner's --limit; the rest counted in "
                     "the property failures_not_listed)")
        ->type_name("N");
    junit
        ->add_option("--template", command.junitTemplate,
                     "a URL added to each failure, {{testcase}} replaced by the case's name "
                     "(deqp-runner's --template)")
        ->type_name("URL");
    junit->add_option("--name", command.junitName, "the testsuite's name")->capture_default_str();
    return junit;
}

// suite junit: the rows read as a stranger's file, the XML written whole or not at all.
int writeJunit(const SuiteCommand& command) {
    const suite::ResultsFile results = suite::readResults(command.junitResults);
    suite::JunitOptions options;
    options.suiteName = command.junitName;
    if (command.junitLimit) options.limit = *command.junitLimit;
    options.urlTemplate = command.junitTemplate;
    const Provenance provenance =
        results.provenance.empty() ? Provenance{} : *results.provenance.front();
    FileSet files;
    files.stage(command.junitOut, suite::junitXml(results.rows, provenance, options));
    files.commit();
    return kExitOk;
}

CLI::App* addReportCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* report = suite.add_subcommand(
        "report", "write a results.csv or failures.csv as report.html, the page a person opens");
    report->add_option("RESULTS", command.reportResults, "a run's results.csv or failures.csv")
        ->type_name("FILE")
        ->required();
    report->add_option("--output,-o", command.reportOut, "the HTML file to write")
        ->type_name("FILE")
        ->required();
    report->add_option("--name", command.reportName,
                       "the suite's name in the page (default: the run's, from its run.json)");
    return report;
}

// suite report: the rows read as a stranger's file; the pictures are the ones in the results'
// folder, linked from wherever the page is written, which is written whole or not at all.
int writeReport(const SuiteCommand& command) {
    namespace fs = std::filesystem;
    const suite::ResultsFile results = suite::readResults(command.reportResults);
    const fs::path folder = fs::absolute(command.reportResults).lexically_normal().parent_path();
    suite::HtmlReportOptions options;
    options.suiteName = command.reportName.value_or("shadelab");
    if (entryInside(folder, "run.json", folder.string()) == EntryKind::RegularFile) {
        const suite::RunRecord run = suite::readRunRecord(folder);
        if (!command.reportName) options.suiteName = run.name;
        options.suiteFile = run.suiteFile;
    }
    const fs::path from = fs::absolute(command.reportOut).lexically_normal().parent_path();
    const std::string prefix = folder.lexically_relative(from).generic_string();
    options.linkPrefix = prefix == "." || prefix.empty() ? "" : prefix + "/";
    options.kept = [folder](const std::string& file) {
        try {
            return entryInside(folder, file, file) == EntryKind::RegularFile;
        } catch (const Error&) {
            return false; // a name that leads outside the folder is no picture of this run
        }
    };
    const Provenance provenance =
        results.provenance.empty() ? Provenance{} : *results.provenance.front();
    FileSet files;
    files.stage(command.reportOut, suite::htmlReport(results.rows, provenance, options));
    files.commit();
    return kExitOk;
}

CLI::App* addDeterminismCommand(CLI::App& suite, SuiteCommand& command) {
    suite::DeterminismOptions& d = command.determinism;
    CLI::App* determinism = suite.add_subcommand(
        "determinism", "run a suite's cases several times cold and list, as a --flakes file, "
                       "every case whose images' bytes differ between runs");
    determinism->add_option("SUITE", d.suiteFile, "the suite file (.toml or .json)")
        ->type_name("FILE")
        ->required();
    determinism->add_option("--output,-o", d.out, "the --flakes file to write")
        ->type_name("FILE")
        ->required();
    determinism
        ->add_option("--runs", d.runs, "how many times each case is run, each in fresh workers")
        ->capture_default_str();
    determinism->add_option("--cases", d.cases,
                            "a regular expression (RE2): only the cases it matches");
    determinism->add_option("--jobs,-j", command.jobs, "worker processes at once")->type_name("N");
    return determinism;
}

CLI::App* addWorkerCommand(CLI::App& suite, SuiteCommand& command) {
    CLI::App* worker = suite.add_subcommand("worker", "");
    worker->group(""); // started by suite run, not by people: not in the help
    worker
        ->add_option("--backends", command.workerBackends,
                     "the backends to start before the first case")
        ->delimiter(',');
    return worker;
}

// suite run: its numbers checked, then the run.
int runCases(const SuiteCommand& command) {
    if (command.jobs < 1 || command.jobs > 1024)
        throw Error("--jobs {}: must be between 1 and 1024 worker processes", command.jobs);
    if (command.run.reruns < 0 || command.run.reruns > 100)
        throw Error("--reruns {}: must be between 0 and 100", command.run.reruns);
    if (!(command.run.timeoutSeconds >= 0.1 && command.run.timeoutSeconds <= 86400.0))
        throw Error("--timeout {}: must be between 0.1 and 86400 seconds",
                    command.run.timeoutSeconds);
    suite::RunOptions options = command.run;
    options.jobs = command.jobs;
    options.shard = shardOf(command);
    options.workerCommand = {"/proc/self/exe", "suite", "worker"};
    return suite::runSuite(options, std::cout, std::cerr);
}

} // namespace

Command addSuiteCommand(CLI::App& app) {
    auto command = std::make_shared<SuiteCommand>();
    CLI::App* sub = app.add_subcommand(
        "suite",
        "pixel-diff runs over a model corpus (a suite file), in long-lived workers; exit 0 "
        "when nothing unexpected failed, 1 otherwise, 2 on error");
    sub->require_subcommand(1);
    CLI::App* run = addRunCommand(*sub, *command);
    CLI::App* list = addListCommand(*sub, *command);
    CLI::App* merge = addMergeCommand(*sub, *command);
    CLI::App* junit = addJunitCommand(*sub, *command);
    CLI::App* report = addReportCommand(*sub, *command);
    CLI::App* determinism = addDeterminismCommand(*sub, *command);
    CLI::App* worker = addWorkerCommand(*sub, *command);

    return [command, sub, run, list, merge, junit, report, determinism, worker]() {
        if (!sub->parsed()) return -1;
        if (worker->parsed()) return runWorker(command->workerBackends);
        if (list->parsed()) return listCases(*command);
        if (merge->parsed())
            return suite::mergeRuns(command->mergeRuns, command->mergeOut, std::cout);
        if (run->parsed()) return runCases(*command);
        if (junit->parsed()) return writeJunit(*command);
        if (report->parsed()) return writeReport(*command);
        if (determinism->parsed()) {
            suite::DeterminismOptions options = command->determinism;
            if (command->jobs < 1 || command->jobs > 1024)
                throw Error("--jobs {}: must be between 1 and 1024 worker processes",
                            command->jobs);
            options.jobs = command->jobs;
            options.workerCommand = {"/proc/self/exe", "suite", "worker"};
            return suite::runDeterminism(options, std::cout);
        }
        return -1;
    };
}

} // namespace shadelab::cli
