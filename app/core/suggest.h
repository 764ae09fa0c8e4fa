#pragma once
// "Did you mean ...?": the nearest of the names a command knows to what the user typed, as git
// and cargo suggest a subcommand. Nearness is the optimal string alignment distance (a typo:
// one letter wrong, missing, extra, or two letters swapped), case ignored.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

// Edits (insert, delete, substitute, swap neighbours) that turn `a` into `b`, case ignored.
std::size_t editDistance(std::string_view a, std::string_view b);

// The candidate nearest to `typed` if it is near enough to be a typo: at most one edit for
// names up to four letters, two for longer ones, or `typed` being a prefix of exactly one
// candidate. Ties go to the first candidate in the list.
std::optional<std::string> nearestName(std::string_view typed,
                                       const std::vector<std::string>& candidates);

// "; did you mean 'render'?" or "".
std::string didYouMean(std::string_view typed, const std::vector<std::string>& candidates);

// "" when `value` is one of `names`, else "'x' is not one of a, b or c; did you mean 'b'?": the
// one wording of a refused name, for option values (cli/option_lists.h) and backend names alike.
std::string notOneOf(std::string_view value, const std::vector<std::string>& names);

// "a, b, c or d".
std::string joinChoices(const std::vector<std::string>& names, std::string_view last = "or");

} // namespace shadelab
