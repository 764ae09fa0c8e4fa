// shadelab suite run|list: pixel-diff runs over a model corpus in long-lived workers
// (app/suite/, docs/suite.md); `suite worker` is the worker, started by `suite run` only.
#include <unistd.h>

#include <iostream>
#include <memory>
#include <thread>

#include "cli/commands.h"
#include "core/error.h"
#include "core/process_info.h"
#include "suite/case_runner.h"
#include "suite/suite_file.h"
#include "suite/suite_run.h"

namespace shadelab::cli {
namespace {

struct SuiteCommand {
    suite::RunOptions run;
    std::string listSuite;
    bool commands = false;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

int listCases(const SuiteCommand& command) {
    const suite::Suite suite = suite::loadSuite(command.listSuite);
    for (const suite::SuiteCase& c : suite.cases) {
        if (!command.commands) {
            std::cout << c.name << '\n';
            continue;
        }
        std::vector<std::string> words = c.compareCommand();
        if (words.empty()) {
            std::cout << "# " << c.name << ": against its golden, which no single command compares\n";
            continue;
        }
        words.insert(words.begin(), "shadelab");
        std::cout << shellCommandLine(words) << '\n';
    }
    return kExitOk;
}

// The worker: requests on stdin, outcomes on the descriptor stdout was. Its own stdout then
// goes to stderr, so that nothing a library prints can break the protocol.
int runWorker() {
    const int protocol = ::dup(1);
    if (protocol < 0 || ::dup2(2, 1) < 0) throw Error("suite worker: cannot set up its output");
    return suite::runWorker(std::cin, protocol);
}

} // namespace

Command addSuiteCommand(CLI::App& app) {
    auto command = std::make_shared<SuiteCommand>();
    CLI::App* sub = app.add_subcommand(
        "suite", "pixel-diff runs over a model corpus (a suite file), in long-lived workers; exit 0 "
                 "when nothing unexpected failed, 1 otherwise, 2 on error");
    sub->require_subcommand(1);

    CLI::App* run = sub->add_subcommand("run", "run a suite's cases; writes results.csv, failures.csv, "
                                               "heat maps and a report into --out");
    run->add_option("SUITE", command->run.suiteFile, "the suite file (.toml or .json)")->type_name("FILE")->required();
    run->add_option("--out", command->run.out, "the folder of the results")->type_name("DIR")->required();
    run->add_option("--baseline", command->run.baseline,
                    "known failures, 'case,status' lines (a previous run's failures.csv)")
        ->type_name("FILE");
    run->add_option("--skips", command->run.skips, "regular expressions of cases not to run, one per line")
        ->type_name("FILE");
    run->add_option("--flakes", command->run.flakes,
                    "regular expressions of cases whose failure is a flake, not a failure")
        ->type_name("FILE");
    run->add_option("--jobs,-j", command->jobs, "worker processes (default: one per hardware thread)")
        ->type_name("N");
    run->add_option("--timeout", command->run.timeoutSeconds,
                    "seconds a case may take before its worker is killed and it is recorded as timeout")
        ->type_name("SECONDS")
        ->capture_default_str();
    run->add_flag("--resume", command->run.resume, "continue the run recorded in --out where it stopped");
    run->add_flag("--update-goldens", command->run.updateGoldens,
                  "draw the cases compared against goldens and store their images as the goldens");

    CLI::App* list = sub->add_subcommand("list", "print a suite's cases, one name per line");
    list->add_option("SUITE", command->listSuite, "the suite file (.toml or .json)")->type_name("FILE")->required();
    list->add_flag("--commands", command->commands, "print each case as the shadelab compare command it runs");

    CLI::App* worker = sub->add_subcommand("worker", "");
    worker->group(""); // started by suite run, not by people: not in the help

    return [command, sub, run, list, worker]() {
        if (!sub->parsed()) return -1;
        if (worker->parsed()) return runWorker();
        if (list->parsed()) return listCases(*command);
        if (run->parsed()) {
            if (command->jobs < 1 || command->jobs > 1024)
                throw Error("--jobs {}: must be between 1 and 1024 worker processes", command->jobs);
            if (!(command->run.timeoutSeconds >= 0.1 && command->run.timeoutSeconds <= 86400.0))
                throw Error("--timeout {}: must be between 0.1 and 86400 seconds", command->run.timeoutSeconds);
            suite::RunOptions options = command->run;
            options.jobs = command->jobs;
            options.workerCommand = {"/proc/self/exe", "suite", "worker"};
            return suite::runSuite(options, std::cout, std::cerr);
        }
        return -1;
    };
}

} // namespace shadelab::cli
