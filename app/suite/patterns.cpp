#include "suite/patterns.h"

#include <re2/re2.h>

#include "core/error.h"
#include "core/text.h"

namespace shadelab::suite {
namespace {

// The matcher's memory: RE2 compiles within it and its DFA caches states within it, falling
// back to its linear NFA when the cache fills (slower, never unbounded).
constexpr std::int64_t kPatternMemory = 8 << 20;  // each pattern alone, for its check
constexpr std::int64_t kMatcherMemory = 64 << 20; // all of them together

RE2::Options options(std::int64_t memory) {
    RE2::Options o;
    o.set_log_errors(false); // the Error says it, once
    o.set_max_mem(memory);
    o.set_never_capture(true); // nothing is extracted: groups cost no capture slots
    return o;
}

// The pattern closed off for a group of its own: a \Q with no \E would quote the rest of the
// alternation.
std::string closed(const std::string& text) {
    bool quoting = false;
    for (std::size_t i = 0; i + 1 < text.size(); ++i) {
        if (text[i] != '\\') continue;
        if (!quoting && text[i + 1] == 'Q')
            quoting = true;
        else if (quoting && text[i + 1] == 'E')
            quoting = false;
        ++i;
    }
    return quoting ? text + "\\E" : text;
}

} // namespace

PatternList::PatternList(std::vector<PatternLine> lines, const std::string& file,
                         const std::string& what)
    : lines_(std::move(lines)) {
    if (lines_.empty()) return;
    std::string any;
    for (const PatternLine& line : lines_) {
        const RE2 alone(line.text, options(kPatternMemory));
        if (!alone.ok())
            throw Error("{}:{}: '{}' is not a regular expression: {}", file, line.line,
                        excerpt(line.text), excerpt(alone.error(), 160));
        any += (any.empty() ? "(?:" : "|(?:") + closed(line.text) + ")";
    }
    auto matcher = std::make_shared<const RE2>(any, options(kMatcherMemory));
    if (!matcher->ok())
        throw Error("{}: its {} patterns together are more than the matcher's {} MiB: {}", what,
                    lines_.size(), kMatcherMemory >> 20, excerpt(matcher->error(), 160));
    any_ = std::move(matcher);
}

bool PatternList::matches(std::string_view name) const {
    return any_ && RE2::PartialMatch(re2::StringPiece(name.data(), name.size()), *any_);
}

} // namespace shadelab::suite
