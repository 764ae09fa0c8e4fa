#pragma once
// What a result file records of the run that made it (bench.json's "provenance"): the command
// line as typed, and when.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shadelab {

// This process's argv (from /proc/self/cmdline), as a shell would take it back: words joined by
// spaces, a word with anything but [A-Za-z0-9_./:=,+-] in single quotes, and a word holding a
// control byte (a line break, a tab, an escape) in $'...' with the byte as \n, \t or \xNN, so
// that the line is one line whatever a path holds (bash, zsh, ksh and POSIX.1-2024 sh read $'...').
// "" where /proc is not mounted.
std::string thisCommandLine();
std::string shellCommandLine(const std::vector<std::string>& words); // the joining and quoting

// ISO 8601 in UTC to the second: "2026-12-22T01:30:00Z".
std::string utcTimestamp(std::chrono::system_clock::time_point time);

// "AMD EPYC (2 hardware threads)": /proc/cpuinfo's model name and the thread count.
std::string machineDescription();

// What a result file says of the run that wrote it: bench.json's "provenance" and the last
// columns of bench.csv and a suite's results.csv.
struct Provenance {
    std::string version;     // "0.1.0"
    std::string commit;      // "20e6b2e1a2b3" (", modified"); "" outside a checkout
    std::string date;        // when the run began, "2026-12-22T01:30:00Z"
    std::string commandLine; // "build/shadelab bench --quick --out out/bench", as typed
    std::string machine;     // machineDescription()
    std::map<std::string, std::string>
        drivers; // "egl" -> "OpenGL ES 3.2 Mesa ..." (the GL strings)
};
// This process's, beginning now; the drivers are the caller's to fill in.
Provenance startProvenance();

// The provenance as bench.json and report.json write it ({"shadelab_version", "commit", "date",
// "command_line", "machine", "drivers"}), and read back from a stranger's file with every value
// checked (core/json_read.h); `where` names the object in the Error.
nlohmann::json provenanceJson(const Provenance& provenance);
Provenance provenanceFromJson(const nlohmann::json& object, const std::string& where);

} // namespace shadelab
