#pragma once
// The regular expressions of --skips and --flakes, which anyone who edits a CI file writes:
// RE2's syntax (the syntax deqp-runner's Rust regexes take, less its few extensions), matched
// anywhere in a case name. RE2 guarantees what a stranger's pattern cannot break: matching time
// linear in the name and the patterns, no recursion on the call stack however deeply the
// pattern nests, and memory bounded by the options set here (docs/suite.md, "Patterns").
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace re2 {
class RE2;
}

namespace shadelab::suite {

struct PatternLine {
    std::string text;     // as written
    std::size_t line = 0; // in its file, 1-based
};

class PatternList {
public:
    PatternList() = default;
    // Compiles each pattern alone (to name the line of a mistake), then all of them as one
    // alternation, the matcher. Throws Error "FILE:LINE: 'TEXT' is not a regular expression:
    // WHY", or "WHAT: ..." when together they pass the matcher's memory limit.
    PatternList(std::vector<PatternLine> lines, const std::string& file, const std::string& what);

    bool matches(std::string_view name) const; // any pattern, anywhere in the name
    std::size_t size() const { return lines_.size(); }
    const std::vector<PatternLine>& lines() const { return lines_; }

private:
    std::vector<PatternLine> lines_;
    std::shared_ptr<const re2::RE2> any_; // (?:p1)|(?:p2)|...
};

} // namespace shadelab::suite
