#include "core/csv.h"

namespace shadelab {

std::string csvField(std::string_view text) {
    if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
    std::string quoted = "\"";
    for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return quoted + '"';
}

std::string csvLine(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i > 0) line += ',';
        line += csvField(fields[i]);
    }
    return line + '\n';
}

std::vector<std::vector<std::string>> parseCsv(std::string_view text, std::size_t* complete,
                                               std::vector<std::size_t>* lines) {
    std::vector<std::vector<std::string>> records;
    std::vector<std::string> record;
    std::string field;
    bool quoted = false, any = false;
    std::size_t line = 1, recordLine = 1;
    if (complete) *complete = 0;
    if (lines) lines->clear();
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char ch = text[i];
        if (ch == '\n') ++line;
        if (quoted) {
            if (ch != '"') field += ch;
            else if (i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
            else quoted = false;
            continue;
        }
        if (ch == '"') quoted = any = true;
        else if (ch == ',') record.push_back(std::move(field)), field.clear(), any = true;
        else if (ch == '\n') {
            if (!field.empty() && field.back() == '\r') field.pop_back();
            record.push_back(std::move(field));
            field.clear();
            records.push_back(std::move(record));
            if (lines) lines->push_back(recordLine);
            recordLine = line;
            record.clear();
            any = false;
            if (complete) *complete = i + 1;
        } else field += ch, any = true;
    }
    if (any || !field.empty()) {
        record.push_back(std::move(field));
        records.push_back(std::move(record));
        if (lines) lines->push_back(recordLine);
    }
    return records;
}

} // namespace shadelab
