#pragma once
// RFC 4180 CSV, the format of bench.csv and of a suite's results.csv, failures.csv and
// baseline: a field with a comma, a quote or a line break is quoted, its quotes doubled.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

std::string csvField(std::string_view text);
std::string csvLine(const std::vector<std::string>& fields); // the fields joined, with "\n"

// The records of a CSV text, read one at a time: only the current record is held, so what a
// file costs is its longest record, not its number of lines (a file of 64 MiB of line breaks
// is 64 Mi empty records, read in constant memory). A record may span lines inside quotes; a
// leading UTF-8 byte order mark (what some editors write) is not part of the first field.
class CsvReader {
public:
    // `what` names the text in messages ("--baseline b.csv"); a record of more than
    // `maxFields` fields is refused as soon as its field past the limit starts.
    CsvReader(std::string_view text, std::size_t maxFields, std::string what);

    // Reads the next record into fields(); false at the end of the text. Throws Error
    // "WHAT:LINE: more than N fields".
    bool next();
    const std::vector<std::string>& fields() const { return fields_; }
    std::size_t line() const { return line_; } // the record's first line, 1-based
    // Whether the record ended with its line break (a last record without one was cut short).
    bool complete() const { return complete_; }
    // The length of the text up to the end of the last complete record read so far.
    std::size_t completeBytes() const { return completeBytes_; }
    // "WHAT:LINE", for a message about the current record.
    std::string where() const;

private:
    std::string_view text_;
    std::size_t maxFields_;
    std::string what_;
    std::size_t at_ = 0, nextLine_ = 1, line_ = 0, completeBytes_ = 0;
    bool complete_ = false;
    std::vector<std::string> fields_;
};

} // namespace shadelab
