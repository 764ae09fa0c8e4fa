#pragma once
// What a run is told to expect, as Mesa CI's deqp-runner takes it:
//   --baseline FILE  known failures: CSV lines "case,status" (a previous run's failures.csv
//                    serves); a case failing with exactly that status is expected-fail, one
//                    that passes is unexpected-pass.
//   --skips FILE     regular expressions, one per line: matching cases are not run (skip).
//   --flakes FILE    regular expressions: a matching case that fails is a flake, not a failure.
// In the pattern files, blank lines and lines starting with '#' are ignored; a pattern matches
// anywhere in the case name, in RE2's syntax (suite/patterns.h: linear time, whatever it says).
// Each file is read in memory and time linear in its size (docs/hostile.md).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "suite/patterns.h"

namespace shadelab::suite {

struct Expectations {
    std::map<std::string, std::string> baseline; // case -> the status it is known to end with
    PatternList skips, flakes;

    bool skipped(const std::string& name) const;
    // The status to record for a case that ended `raw` (pass, warn, fail, crash, timeout).
    std::string statusOf(const std::string& name, const std::string& raw) const;
    std::string expected(const std::string& name) const; // the baseline's status, or ""
};

// Throws Error "FILE:LINE: what is wrong" for a line it cannot use.
Expectations loadExpectations(const std::optional<std::filesystem::path>& baseline,
                              const std::optional<std::filesystem::path>& skips,
                              const std::optional<std::filesystem::path>& flakes);

// The statuses a run records, and which of them fail it.
inline constexpr const char* kStatuses[] = {"pass",    "warn", "fail",          "crash",
                                            "timeout", "skip", "expected-fail", "unexpected-pass",
                                            "flake"};
bool failsTheRun(const std::string& status); // fail, crash, timeout, unexpected-pass

} // namespace shadelab::suite
