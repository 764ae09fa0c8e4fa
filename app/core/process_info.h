#pragma once
// What a result file records of the run that made it (bench.json's "provenance"): the command
// line as typed, and when.
#include <chrono>
#include <string>
#include <vector>

namespace shadelab {

// This process's argv (from /proc/self/cmdline), as a POSIX shell would take it back: words
// joined by spaces, a word with anything but [A-Za-z0-9_./:=,+-] in single quotes.
// "" where /proc is not mounted.
std::string thisCommandLine();
std::string shellCommandLine(const std::vector<std::string>& words); // the joining and quoting

// ISO 8601 in UTC to the second: "2026-12-22T01:30:00Z".
std::string utcTimestamp(std::chrono::system_clock::time_point time);

} // namespace shadelab
