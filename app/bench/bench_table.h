#pragma once
// The bench's results as a table: one row per cell, the columns named once here so the CSV
// and the JSON cannot disagree.
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_run.h"

namespace shadelab::bench {

// std::monostate: no value in this row (an auto column of a flat cell): empty in the CSV, null in
// the JSON.
using CellValue = std::variant<std::monostate, std::string, long long, double>;

// What reading a row back needs besides its value: where it is (for messages), and the file's
// config (a row names its scene, which the config describes).
struct ColumnReader {
    std::string where; // "rows[3]"
    const char* key;   // the column's name
    const BenchConfig& config;
};

// A column of bench.csv and bench.json, written by `value` and read back (`bench --from`) by
// `read`, which is given the row's value or null where the row has none (files from before a
// column existed); `read` is null for a column computed from others.
struct Column {
    const char* name;
    const char* meaning; // for docs and --help
    CellValue (*value)(const BenchRow& row);
    void (*read)(BenchRow& row, const nlohmann::json* value, const ColumnReader& reader);
};

const std::vector<Column>& benchColumns();

std::string csvText(const BenchResults& results);
nlohmann::json jsonDocument(const BenchResults& results); // {"config", "backends", "rows", ...}

// The results again from a jsonDocument() (`bench --from`): config, rows, backends, exact
// image list and times; not the images (the contact sheet's renders, the exact images), which
// the JSON does not hold. Throws Error naming the first key that is missing or wrong.
BenchResults resultsFromJson(const nlohmann::json& document);

// resultsFromJson of a bench.json on disk, read as every file shadelab is given (at most 1 GiB,
// a regular file). Throws Error "WHAT: ..." for a file it cannot read and "WHAT: not a
// bench.json: ..." naming the first problem otherwise (`bench --from`, `--durations`, `--merge`).
BenchResults readBenchJson(const std::filesystem::path& path, const std::string& what);
// The same from the file's text (a shard's bench.json read inside its folder).
BenchResults resultsFromText(std::string_view text, const std::string& what);

} // namespace shadelab::bench
