#pragma once
// What a run folder says of itself, as `suite merge` and `suite run --resume` read it back from
// a folder that may be a stranger's (a CI artifact): run.json, what the run was (its suite, its
// shard and the cases the shard holds), and report.json's figures. Every value is checked for
// its type and range before anything is sized by it, and every name for the case-name grammar,
// so a file can neither exhaust memory nor smuggle a path (docs/hostile.md).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/process_info.h"
#include "core/shards.h"

namespace shadelab::suite {

// More cases than a suite may expand to (suite_file.h's limit) are no suite's.
inline constexpr std::size_t kMaxSuiteCases = 1'000'000;

struct RunRecord {
    std::string suiteFile, name, hash;
    std::size_t cases = 0; // in the whole suite
    Shard shard;
    std::string split = "hash";       // or "durations"
    std::vector<std::size_t> indices; // the shard's cases: their places in the suite, ascending
    std::vector<std::string> names;   // and their names
};
nlohmann::json toJson(const RunRecord& record);
// FOLDER/run.json, checked: Error "FOLDER/run.json: ..." naming the key.
RunRecord readRunRecord(const std::filesystem::path& folder);

// What suite merge takes from a shard's report.json.
struct ReportRecord {
    bool complete = false;
    double seconds = 0.0;
    int jobs = 0, workersStarted = 0;
    double workerStartSeconds = 0.0;
    std::string suiteFile;
    Provenance provenance;
};
ReportRecord readReportRecord(const std::filesystem::path& folder);

} // namespace shadelab::suite
