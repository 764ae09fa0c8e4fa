#pragma once
// `shadelab suite determinism` (docs/suite.md, "Determinism"): the chosen cases of a suite run
// RUNS times, each time in workers started for that run ("cold": nothing of an earlier run's
// processes left), and every case whose images' bytes are not the same every time reported
// with its rate, as a --flakes file: a comment with the rate, the date and the shadelab and
// Mesa versions above each case's pattern, so the list reads back as it was found.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace shadelab::suite {

struct DeterminismOptions {
    std::filesystem::path suiteFile;
    std::filesystem::path out; // the --flakes file written (whole or not at all)
    int runs = 3;
    int jobs = 1;
    double timeoutSeconds = 60.0;
    std::optional<std::string> cases; // a regular expression (RE2): the cases to run; all without
    std::vector<std::string> workerCommand;
};

// Exit 0 when every case drew the same bytes every time, 1 otherwise; throws Error for a
// suite, a pattern or a file problem. Cases that fail to draw (crash, timeout) count as
// differing only if their image hashes differ.
int runDeterminism(const DeterminismOptions& options, std::ostream& out);

// A pattern that matches `name` and only it, anywhere-matching made whole: ^name$ with RE2's
// metacharacters escaped.
std::string exactPattern(const std::string& name);

} // namespace shadelab::suite
