#pragma once
// `shadelab bench --merge SHARD...` (docs/usage.md, "The bench in shards"): the shards of one
// matrix, each a `bench --shard K/N` run wherever the scheduler put it, as one result for the
// charts, the report and `bench --from`. The merged result keeps, per shard, the machine and build
// that measured its groups (ShardRecord), and every row knows its shard.
#include <filesystem>
#include <vector>

#include "bench/bench_run.h"

namespace shadelab::bench {

// Each of `shards` is a shard's --out folder or its bench.json. Throws Error, in one line
// naming the file, for a file that is not a shard's bench.json or is a merge already; shards of
// another matrix (naming the first setting that differs), another N or another kind of split
// (hash, durations); a shard given twice or
// missing; a group in two shards or in none (shards cut by different --durations); and a
// shard whose rows are not exactly the cells of its groups (cut short, or edited). The rows
// come in the matrix's order.
// `folders` (if given) gets the folder of each shard's bench.json, by the merged shard records.
BenchResults mergeShards(const std::vector<std::filesystem::path>& shards,
                         std::vector<std::filesystem::path>* folders = nullptr);

// The bench.json a SHARD argument names: the file, or bench.json in the folder.
std::filesystem::path benchJsonOf(const std::filesystem::path& shard);

} // namespace shadelab::bench
