#include "suite/junit.h"

#include <fmt/format.h>

namespace shadelab::suite {
namespace {

// The length of the UTF-8 sequence at `text[i]`, or 0 where it is not one (overlong forms,
// surrogates and code points past U+10FFFF included).
std::size_t utf8Length(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned codePoint = 0, smallest = 0;
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2, codePoint = lead & 0x1Fu, smallest = 0x80;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3, codePoint = lead & 0x0Fu, smallest = 0x800;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4, codePoint = lead & 0x07u, smallest = 0x10000;
    } else {
        return 0;
    }
    if (i + length > text.size()) return 0;
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
        codePoint = (codePoint << 6) | (byte(i + k) & 0x3Fu);
    }
    const bool surrogate = codePoint >= 0xD800 && codePoint <= 0xDFFF;
    return codePoint < smallest || surrogate || codePoint > 0x10FFFF ? 0 : length;
}

std::string withCase(std::string text, std::string_view caseName) {
    const std::string placeholder = "{{testcase}}", value = percentEncoded(caseName);
    for (std::size_t at = 0; (at = text.find(placeholder, at)) != std::string::npos;
         at += value.size())
        text.replace(at, placeholder.size(), value);
    return text;
}

// "fail" etc.: which element a status is written as, or "" for a plain pass.
const char* elementOf(const std::string& status) {
    if (status == "fail" || status == "unexpected-pass") return "failure";
    if (status == "crash" || status == "timeout") return "error";
    if (status == "skip" || status == "expected-fail") return "skipped";
    if (status == "flake") return "flakyFailure";
    return "";
}

std::string firstLine(std::string_view text) {
    return std::string(text.substr(0, text.find('\n')));
}

// JUnit's timestamp is ISO 8601 without a zone (Ant's schema): the provenance's UTC date, its
// "Z" dropped.
std::string junitTimestamp(std::string date) {
    if (!date.empty() && date.back() == 'Z') date.pop_back();
    return date;
}

struct Counts {
    std::size_t tests = 0, failures = 0, errors = 0, skipped = 0, notListed = 0;
    double seconds = 0.0;
};

// One <testcase>: its classname and name, its outcome's element, its output.
std::string testcaseXml(const ResultRow& row, const JunitOptions& options) {
    const std::size_t slash = row.name.find('/');
    const std::string classname = slash == std::string::npos ? row.name : row.name.substr(0, slash);
    const std::string name = slash == std::string::npos ? row.name : row.name.substr(slash + 1);
    std::string xml = fmt::format(R"(    <testcase classname="{}" name="{}" time="{:.3f}")",
                                  xmlEscaped(classname), xmlEscaped(name), row.seconds);
    const std::string element = elementOf(row.status);
    std::string detail = row.detail.empty() ? row.status : row.detail;
    if (!row.expected.empty()) detail += fmt::format(" (the baseline expected {})", row.expected);
    if (!options.urlTemplate.empty() && (element == "failure" || element == "error"))
        detail.append("\n").append(withCase(options.urlTemplate, row.name));
    std::string body;
    if (!element.empty())
        body += fmt::format(R"(      <{} type="{}" message="{}">{}</{}>)", element, row.status,
                            xmlEscaped(firstLine(detail)), xmlEscaped(detail), element) +
                "\n";
    std::string out = row.status == "warn" ? row.detail : row.status == "flake" ? "flake" : "";
    if (!row.heatmap.empty())
        out.append(out.empty() ? "" : "\n").append(fmt::format("[[ATTACHMENT|{}]]", row.heatmap));
    if (!out.empty()) body += fmt::format("      <system-out>{}</system-out>\n", xmlEscaped(out));
    return xml + (body.empty() ? "/>\n" : ">\n" + body + "    </testcase>\n");
}

std::string propertiesXml(const Provenance& p, const Counts& counts) {
    std::vector<std::pair<std::string, std::string>> properties = {
        {"shadelab_version", p.version}, {"commit", p.commit},   {"date", p.date},
        {"command_line", p.commandLine}, {"machine", p.machine},
    };
    for (const auto& [backend, driver] : p.drivers)
        properties.emplace_back("driver:" + backend, driver);
    if (counts.notListed > 0)
        properties.emplace_back("failures_not_listed", std::to_string(counts.notListed));
    std::string xml = "    <properties>\n";
    for (const auto& [name, value] : properties)
        xml += fmt::format(R"(      <property name="{}" value="{}"/>)", xmlEscaped(name),
                           xmlEscaped(value)) +
               "\n";
    return xml + "    </properties>\n";
}

} // namespace

std::string percentEncoded(std::string_view text) {
    std::string out;
    for (unsigned char c : text) {
        const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                           (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~' ||
                           c == '/';
        if (plain)
            out += static_cast<char>(c);
        else
            out += fmt::format("%{:02X}", c);
    }
    return out;
}

std::string xmlEscaped(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c >= 0x80) {
            const std::size_t length = utf8Length(text, i);
            if (length == 0) {
                out += fmt::format("\\x{:02x}", c);
                ++i;
            } else {
                out.append(text.substr(i, length));
                i += length;
            }
            continue;
        }
        ++i;
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        case '\t':
            out += "&#9;";
            break;
        case '\n':
            out += "&#10;";
            break;
        case '\r':
            out += "&#13;";
            break;
        default:
            if (c < 0x20 || c == 0x7f)
                out += fmt::format("\\x{:02x}", c);
            else
                out += static_cast<char>(c);
        }
    }
    return out;
}

std::string junitXml(const std::vector<ResultRow>& rows, const Provenance& provenance,
                     const JunitOptions& options) {
    Counts counts;
    std::size_t failingListed = 0;
    std::string testcases;
    for (const ResultRow& row : rows) {
        const std::string element = elementOf(row.status);
        const bool failing = element == "failure" || element == "error";
        if (failing && failingListed == options.limit) {
            ++counts.notListed;
            continue;
        }
        failingListed += failing;
        ++counts.tests;
        counts.failures += element == "failure";
        counts.errors += element == "error";
        counts.skipped += element == "skipped";
        counts.seconds += row.seconds;
        testcases += testcaseXml(row, options);
    }
    const std::string name = xmlEscaped(options.suiteName);
    return fmt::format(
               R"(<?xml version="1.0" encoding="UTF-8"?>)"
               "\n"
               R"(<testsuites name="{}" tests="{}" failures="{}" errors="{}" skipped="{}" time="{:.3f}">)"
               "\n"
               R"(  <testsuite name="{}" tests="{}" failures="{}" errors="{}" skipped="{}" time="{:.3f}" timestamp="{}">)"
               "\n",
               name, counts.tests, counts.failures, counts.errors, counts.skipped, counts.seconds,
               name, counts.tests, counts.failures, counts.errors, counts.skipped, counts.seconds,
               xmlEscaped(junitTimestamp(provenance.date))) +
           propertiesXml(provenance, counts) + testcases + "  </testsuite>\n</testsuites>\n";
}

} // namespace shadelab::suite
