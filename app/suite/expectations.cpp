#include "suite/expectations.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/suggest.h"
#include "core/text.h"

namespace shadelab::suite {
namespace {

// A baseline may be a whole failures.csv; a pattern list is text a person writes.
constexpr std::uintmax_t kMaxBaselineBytes = 64u << 20;
constexpr std::uintmax_t kMaxPatternBytes = 4u << 20;
constexpr std::size_t kMaxBaselineFields = 64; // results.csv has 22

std::vector<std::uint8_t> readBytes(const std::filesystem::path& file, const std::string& option,
                                    std::uintmax_t limit) {
    return readRegularFile(file, limit, option + " " + file.string());
}

PatternList readPatterns(const std::filesystem::path& file, const std::string& option) {
    const std::vector<std::uint8_t> bytes = readBytes(file, option, kMaxPatternBytes);
    std::string_view text = textOf(bytes);
    if (text.starts_with("\xEF\xBB\xBF"))
        text.remove_prefix(3); // a byte order mark an editor wrote
    std::vector<PatternLine> lines;
    std::size_t start = 0;
    for (std::size_t number = 1; start < text.size(); ++number) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line = text.substr(start, end - start);
        start = end + 1;
        // Blanks around a pattern are not part of it (a pattern for a space: [ ]).
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string_view::npos || line[first] == '#') continue;
        lines.push_back(
            {std::string(line.substr(first, line.find_last_not_of(" \t\r") - first + 1)), number});
    }
    return PatternList(std::move(lines), file.string(), option + " " + file.string());
}

} // namespace

bool failsTheRun(const std::string& status) {
    return status == "fail" || status == "crash" || status == "timeout" ||
           status == "unexpected-pass";
}

bool Expectations::skipped(const std::string& name) const { return skips.matches(name); }

std::string Expectations::expected(const std::string& name) const {
    const auto it = baseline.find(name);
    return it == baseline.end() ? "" : it->second;
}

std::string Expectations::statusOf(const std::string& name, const std::string& raw) const {
    const bool failed = raw == "fail" || raw == "crash" || raw == "timeout";
    if (failed && flakes.matches(name)) return "flake";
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
        const std::vector<std::uint8_t> bytes =
            readBytes(*baseline, "--baseline", kMaxBaselineBytes);
        CsvReader reader(textOf(bytes), kMaxBaselineFields, baseline->string());
        const std::vector<std::string> failing{"fail", "crash", "timeout"};
        for (bool first = true; reader.next(); first = false) {
            const std::vector<std::string>& r = reader.fields();
            if ((r.size() == 1 && r[0].empty()) || r[0].starts_with('#')) continue;
            if (first && r[0] == "case") continue; // a results.csv or failures.csv header
            if (r.size() < 2) throw Error("{}: expected 'case,status'", reader.where());
            if (const std::string refusal = notOneOf(r[1], failing); !refusal.empty())
                throw Error("{}: {}: a baseline lists what is known to fail: {}", reader.where(),
                            excerpt(r[0]), refusal);
            e.baseline[r[0]] = r[1];
        }
    }
    if (skips) e.skips = readPatterns(*skips, "--skips");
    if (flakes) e.flakes = readPatterns(*flakes, "--flakes");
    return e;
}

} // namespace shadelab::suite
