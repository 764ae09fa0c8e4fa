#include "suite/run_record.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/inside.h"
#include "core/json_read.h"
#include "core/text.h"
#include "suite/suite_case.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// run.json lists a million names at most, report.json its failures: both well under this.
constexpr std::uintmax_t kMaxRunFileBytes = 1u << 30;
// What these files nest (report.json: 4 levels): a deeper one is no run's.
constexpr std::size_t kMaxRunFileDepth = 16;

json readRunJson(const fs::path& folder, const char* name) {
    const std::string what = (folder / name).string();
    const std::vector<std::uint8_t> bytes = readFileInside(folder, name, kMaxRunFileBytes, what);
    return parseStrangerJson(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
        kMaxRunFileDepth, what);
}

} // namespace

json toJson(const RunRecord& r) {
    return {{"suite", r.suiteFile}, {"name", r.name},          {"hash", r.hash},
            {"cases", r.cases},     {"shard", r.shard.text()}, {"split", r.split},
            {"indices", r.indices}, {"names", r.names}};
}

RunRecord readRunRecord(const fs::path& folder) {
    const std::string what = (folder / "run.json").string();
    const json j = readRunJson(folder, "run.json");
    RunRecord r;
    r.suiteFile = jsonString(j, "suite", what, 4096);
    r.name = jsonString(j, "name", what, 4096);
    r.hash = jsonString(j, "hash", what, 64);
    r.cases = static_cast<std::size_t>(jsonInteger(j, "cases", what, 0, kMaxSuiteCases));
    r.shard = parseShard(jsonString(j, "shard", what, 64), what + ": \"shard\"");
    r.split = jsonString(j, "split", what, 64);
    if (r.split != "hash" && r.split != "durations")
        throw Error("{}: \"split\" '{}' is not hash or durations", what, excerpt(r.split));
    const json& indices = jsonArray(j, "indices", what, r.cases);
    const json& names = jsonArray(j, "names", what, r.cases);
    if (indices.size() != names.size())
        throw Error("{}: {} indices and {} names: they differ in number", what, indices.size(),
                    names.size());
    r.indices.reserve(indices.size());
    r.names.reserve(names.size());
    for (std::size_t i = 0; i < indices.size(); ++i) {
        const std::string at = fmt::format("{}: indices[{}]", what, i);
        const auto index = static_cast<std::size_t>(
            jsonIntegerValue(indices[i], at, 0, static_cast<std::int64_t>(r.cases) - 1));
        if (!r.indices.empty() && index <= r.indices.back())
            throw Error("{}: {} does not come after {} (the list ascends, each case once)", at,
                        index, r.indices.back());
        r.indices.push_back(index);
        std::string name = jsonStringValue(names[i], fmt::format("{}: names[{}]", what, i), 4096);
        if (const std::string problem = caseNameProblem(name); !problem.empty())
            throw Error("{}: names[{}]: '{}' is not a case name: {}", what, i, excerpt(name),
                        problem);
        r.names.push_back(std::move(name));
    }
    return r;
}

ReportRecord readReportRecord(const fs::path& folder) {
    const std::string what = (folder / "report.json").string();
    const json j = readRunJson(folder, "report.json");
    ReportRecord r;
    r.complete = jsonBool(j, "complete", what);
    r.seconds = jsonNumber(j, "seconds", what, 0.0, 1e9);
    r.jobs = static_cast<int>(jsonInteger(j, "jobs", what, 0, 1024));
    r.workersStarted = static_cast<int>(jsonInteger(j, "workers_started", what, 0, 1 << 30));
    r.workerStartSeconds = jsonNumber(j, "worker_start_seconds", what, 0.0, 1e12);
    r.suiteFile = jsonString(jsonObject(j, "suite", what), "file", what + ": \"suite\"", 4096);
    r.provenance = provenanceFromJson(jsonObject(j, "provenance", what), what + ": \"provenance\"");
    return r;
}

} // namespace shadelab::suite
