#pragma once
// RFC 4180 CSV, the format of bench.csv and of a suite's results.csv, failures.csv and
// baseline: a field with a comma, a quote or a line break is quoted, its quotes doubled.
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

std::string csvField(std::string_view text);
std::string csvLine(const std::vector<std::string>& fields); // the fields joined, with "\n"

// The records of `text`, each a list of fields. A record may span lines inside quotes. A last
// record without its line break is returned too, and `complete` (if given) is set to the
// length of `text` up to the end of the last complete record (what survives a write cut short).
// `lines` (if given) gets each record's first line number (1-based; a quoted field may hold
// line breaks).
std::vector<std::vector<std::string>> parseCsv(std::string_view text, std::size_t* complete = nullptr,
                                               std::vector<std::size_t>* lines = nullptr);

} // namespace shadelab
