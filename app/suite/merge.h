#pragma once
// `shadelab suite merge DIR... --out DIR`: the shards of one suite, run wherever the scheduler
// put them, as one run (docs/suite.md, "Shards"). It refuses, in one line, shards of different
// suites (the case-list hash) or splits, a shard given twice, a case in two shards or in none,
// and a shard whose run did not complete; then writes the merged results.csv and failures.csv
// (in the suite's order, each row keeping the provenance of the machine that ran it),
// report.json and report.md, with each shard's summed case durations and their balance.
#include <filesystem>
#include <ostream>
#include <vector>

namespace shadelab::suite {

// Exit code: 0 when nothing failed the merged run, 1 otherwise; throws Error for a refusal.
int mergeRuns(const std::vector<std::filesystem::path>& runs, const std::filesystem::path& out,
              std::ostream& stream);

} // namespace shadelab::suite
