#pragma once
// Library and driver messages come in lines; shadelab's errors are one line.
#include <string>
#include <vector>

namespace shadelab {

// The lines of `text` without trailing spaces or carriage returns, empty ones dropped.
inline std::vector<std::string> nonEmptyLines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

} // namespace shadelab
