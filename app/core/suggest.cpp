#include "core/suggest.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "core/text.h"

namespace shadelab {

std::size_t editDistance(std::string_view a, std::string_view b) {
    const auto same = [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) ==
               std::tolower(static_cast<unsigned char>(y));
    };
    // Three rows of the dynamic-programming table: the swap of two neighbours looks two back.
    std::vector<std::size_t> older(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitution = previous[j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
            if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
                current[j] = std::min(current[j], older[j - 2] + 1);
        }
        std::swap(older, previous);
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::optional<std::string> nearestName(std::string_view typed,
                                       const std::vector<std::string>& candidates) {
    if (typed.empty()) return std::nullopt;
    const std::size_t allowed = typed.size() <= 4 ? 1 : 2;
    std::optional<std::string> best;
    std::size_t bestDistance = allowed + 1;
    for (const std::string& name : candidates) {
        const std::size_t d = editDistance(typed, name);
        if (d < bestDistance) {
            best = name;
            bestDistance = d;
        }
    }
    if (best) return best;
    // An abbreviation ("--back" for "--backend") when only one name starts with it.
    std::optional<std::string> prefixed;
    for (const std::string& name : candidates) {
        if (name.size() > typed.size() &&
            std::equal(typed.begin(), typed.end(), name.begin(), [](char x, char y) {
                return std::tolower(static_cast<unsigned char>(x)) ==
                       std::tolower(static_cast<unsigned char>(y));
            })) {
            if (prefixed) return std::nullopt;
            prefixed = name;
        }
    }
    return prefixed;
}

std::string didYouMean(std::string_view typed, const std::vector<std::string>& candidates) {
    const auto name = nearestName(typed, candidates);
    return name ? fmt::format("; did you mean '{}'?", *name)
                : std::string(); // "..." + string: GCC 12's false -Wrestrict
}

std::string notOneOf(std::string_view value, const std::vector<std::string>& names) {
    if (std::find(names.begin(), names.end(), value) != names.end()) return {};
    return fmt::format("'{}' is not one of {}{}", printable(value), joinChoices(names),
                       didYouMean(value, names));
}

std::string joinChoices(const std::vector<std::string>& names, std::string_view last) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) text += i + 1 == names.size() ? fmt::format(" {} ", last) : std::string(", ");
        text += names[i];
    }
    return text;
}

} // namespace shadelab
