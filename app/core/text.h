#pragma once
// Text helpers: library and driver messages come in lines; shadelab's errors are one line.
#include <string>
#include <string_view>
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
        while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
            line.pop_back();
        if (!line.empty()) lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

// `text` with every `from` replaced by `to`, left to right; a replacement is not searched again
// (so `to` may contain `from`). `from` must not be empty.
inline std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    return text;
}

// `text` safe to print on a terminal: bytes from a file (a URI, a name, an extension) may hold
// a newline, NUL or an ANSI escape sequence, which would forge lines or colours. Control bytes
// (below 0x20, and 0x7f) become \xNN, a backslash becomes \\; everything else, UTF-8
// included, is left as it is.
inline std::string printable(std::string_view text) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (unsigned char c : text) {
        if (c == '\\') {
            out += "\\\\";
        } else if (c < 0x20 || c == 0x7f) {
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

// `text` cut to its first `limit` bytes with the length said ("aaaa... (100000 bytes)"), a NUL
// byte shown as U+2400 (an exception's what() would end at it): a stranger's value in a message
// that a person reads. The CLI prints every message printable(), which escapes the rest.
inline std::string excerpt(std::string_view text, std::size_t limit = 80) {
    std::string out;
    for (char c : text.substr(0, limit))
        out += c == '\0' ? std::string("\u2400") : std::string(1, c);
    if (text.size() > limit) out += "... (" + std::to_string(text.size()) + " bytes)";
    return out;
}

// 1234567 as "1,234,567": counts a person reads at a glance (a label across a room).
inline std::string withThousands(unsigned long long value) {
    std::string digits = std::to_string(value), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

} // namespace shadelab
