#include "cli/choices.h"

#include "core/suggest.h"

namespace shadelab::cli {

namespace {
// How help shows the names: {a,b,c}.
std::string braced(const std::vector<std::string>& names) {
    std::string text = "{";
    for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + names[i];
    return text + "}";
}
} // namespace

CLI::Validator oneOf(std::vector<std::string> names) {
    const std::string description = braced(names);
    return CLI::Validator(
        [names](std::string& value) { return notOneOf(value, names); }, description, "one of");
}

} // namespace shadelab::cli
