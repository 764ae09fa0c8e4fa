#include "suite/expectations.h"

#include <algorithm>
#include <sstream>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/suggest.h"

namespace shadelab::suite {
namespace {

constexpr std::uintmax_t kMaxListBytes = 64u << 20;

std::string readText(const std::filesystem::path& file, const std::string& option) {
    const auto bytes = readRegularFile(file, kMaxListBytes, option + " " + file.string());
    return {bytes.begin(), bytes.end()};
}

std::vector<Pattern> readPatterns(const std::filesystem::path& file, const std::string& option) {
    std::istringstream in(readText(file, option));
    std::vector<Pattern> patterns;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        // Blanks around a pattern are not part of it (a pattern for a space: [ ]).
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
        const std::string source = fmt::format("{}:{}", file.string(), number);
        try {
            patterns.push_back({std::regex(line, std::regex::ECMAScript | std::regex::optimize), line, source});
        } catch (const std::regex_error& e) {
            throw Error("{}: '{}' is not a regular expression: {}", source, line, e.what());
        }
    }
    return patterns;
}

bool anyMatch(const std::vector<Pattern>& patterns, const std::string& name) {
    return std::any_of(patterns.begin(), patterns.end(), [&](const Pattern& p) { return std::regex_search(name, p.regex); });
}

} // namespace

bool failsTheRun(const std::string& status) {
    return status == "fail" || status == "crash" || status == "timeout" || status == "unexpected-pass";
}

bool Expectations::skipped(const std::string& name) const { return anyMatch(skips, name); }

std::string Expectations::expected(const std::string& name) const {
    const auto it = baseline.find(name);
    return it == baseline.end() ? "" : it->second;
}

std::string Expectations::statusOf(const std::string& name, const std::string& raw) const {
    const bool failed = raw == "fail" || raw == "crash" || raw == "timeout";
    if (failed && anyMatch(flakes, name)) return "flake";
    const std::string known = expected(name);
    if (known.empty()) return raw;
    if (raw == known) return "expected-fail";
    if (!failed) return "unexpected-pass";
    return raw; // failed, but not as the baseline says: a new failure
}

Expectations loadExpectations(const std::optional<std::filesystem::path>& baseline,
                              const std::optional<std::filesystem::path>& skips,
                              const std::optional<std::filesystem::path>& flakes) {
    Expectations e;
    if (baseline) {
        std::vector<std::size_t> lines;
        const std::vector<std::vector<std::string>> records = parseCsv(readText(*baseline, "--baseline"), nullptr, &lines);
        const std::vector<std::string> failing{"fail", "crash", "timeout"};
        for (std::size_t i = 0; i < records.size(); ++i) {
            const std::vector<std::string>& r = records[i];
            const std::string source = fmt::format("{}:{}", baseline->string(), lines[i]);
            if (r.empty() || (r.size() == 1 && r[0].empty()) || r[0].starts_with('#')) continue;
            if (i == 0 && r[0] == "case") continue; // a results.csv or failures.csv header
            if (r.size() < 2) throw Error("{}: expected 'case,status'", source);
            if (const std::string refusal = notOneOf(r[1], failing); !refusal.empty())
                throw Error("{}: {}: a baseline lists what is known to fail: {}", source, r[0], refusal);
            e.baseline[r[0]] = r[1];
        }
    }
    if (skips) e.skips = readPatterns(*skips, "--skips");
    if (flakes) e.flakes = readPatterns(*flakes, "--flakes");
    return e;
}

} // namespace shadelab::suite
