#pragma once
// A failing case's files beside its row, as `suite run` writes them and `suite merge` carries
// them along (docs/suite.md, "What a run writes"): heatmaps/CASE.png, the difference picture of
// a failed comparison, with actual/CASE.png and expected/CASE.png, the two images it compared
// (the case's backend's, and its `against`'s or golden), which report.html shows side by side
// (the row names the heat map only: the other two are found by the same name), and
// logs/CASE.log, what a crashed or timed-out worker wrote to stderr, which the row's detail names
// at its end as " (log: logs/CASE.log)".
#include <optional>
#include <string>

namespace shadelab::suite {

std::string heatmapFile(const std::string& caseName);  // "heatmaps/CASE.png"
std::string actualFile(const std::string& caseName);   // "actual/CASE.png"
std::string expectedFile(const std::string& caseName); // "expected/CASE.png"
std::string logFile(const std::string& caseName);      // "logs/CASE.log"
// What a row's detail ends in when the case has a log.
std::string logNote(const std::string& log); // " (log: logs/CASE.log)"
// The file a detail's log note names, if the detail ends in one.
std::optional<std::string> notedLog(const std::string& detail);

} // namespace shadelab::suite
