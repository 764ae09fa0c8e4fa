#pragma once
// The bench's results as a table: one row per cell, the columns named once here so the CSV
// and the JSON cannot disagree.
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_run.h"

namespace shadelab::bench {

using CellValue = std::variant<std::string, long long, double>;

struct Column {
    const char* name;
    const char* meaning; // for docs and --help
    CellValue (*value)(const BenchRow& row);
};

const std::vector<Column>& benchColumns();

std::string csvText(const BenchResults& results);
nlohmann::json jsonDocument(const BenchResults& results); // {"config", "backends", "rows", ...}

} // namespace shadelab::bench
