#pragma once
// `shadelab suite run`: a suite's cases over long-lived workers, with deqp-runner's baseline,
// skips and flakes, results written as each case ends, and --resume after a stop.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "suite/shards.h"

namespace shadelab::suite {

struct RunOptions {
    std::filesystem::path suiteFile, out;
    std::optional<std::filesystem::path> baseline, skips, flakes;
    int jobs = 1;
    double timeoutSeconds = 60.0;
    bool resume = false;
    bool updateGoldens = false;
    std::optional<Shard> shard;                     // run only shard K of N
    std::optional<std::filesystem::path> durations; // split by an earlier results.csv's durations
    std::vector<std::string> workerCommand;         // {"/proc/self/exe", "suite", "worker"}
    // --reruns N: a case whose failure (fail, crash, timeout) would fail the run is run again,
    // up to N times, each time in a fresh worker; one that then passes is a flake.
    int reruns = 0;
};

// Returns the exit code: 0 when nothing failed the run, 1 otherwise. Throws Error for a suite,
// expectation or output problem (exit 2). A SIGTERM, SIGINT or SIGHUP stops the workers, leaves
// every file complete (results.csv holds the cases that ended) and then ends the process by
// the same signal.
int runSuite(const RunOptions& options, std::ostream& out, std::ostream& err);

} // namespace shadelab::suite
