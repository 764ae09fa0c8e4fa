#include "core/csv.h"

#include <fmt/format.h>

#include "core/error.h"

namespace shadelab {

std::string csvField(std::string_view text) {
    if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
    std::string quoted = "\"";
    for (char ch : text)
        quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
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

CsvReader::CsvReader(std::string_view text, std::size_t maxFields, std::string what)
    : text_(text), maxFields_(maxFields), what_(std::move(what)) {
    if (text_.starts_with("\xEF\xBB\xBF")) at_ = 3;
}

std::string CsvReader::where() const { return fmt::format("{}:{}", what_, line_); }

bool CsvReader::next() {
    fields_.clear();
    if (at_ >= text_.size()) return false;
    line_ = nextLine_;
    complete_ = false;
    std::string field;
    bool quoted = false;
    const auto endField = [&] {
        if (fields_.size() == maxFields_)
            throw Error("{}: more than {} fields in a record", where(), maxFields_);
        fields_.push_back(std::move(field));
        field.clear();
    };
    for (; at_ < text_.size(); ++at_) {
        const char ch = text_[at_];
        if (ch == '\n') ++nextLine_;
        if (quoted) {
            if (ch != '"')
                field += ch;
            else if (at_ + 1 < text_.size() && text_[at_ + 1] == '"')
                field += '"', ++at_;
            else
                quoted = false;
            continue;
        }
        if (ch == '"')
            quoted = true;
        else if (ch == ',')
            endField();
        else if (ch == '\n') {
            if (!field.empty() && field.back() == '\r') field.pop_back();
            endField();
            ++at_;
            complete_ = true;
            completeBytes_ = at_;
            return true;
        } else
            field += ch;
    }
    endField(); // the last record, without its line break
    return true;
}

} // namespace shadelab
