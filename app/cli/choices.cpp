#include "cli/choices.h"

#include <algorithm>

#include "cli/suggest.h"
#include "core/text.h"

namespace shadelab::cli {

CLI::Validator oneOf(std::vector<std::string> names) {
    std::string description = "{";
    for (std::size_t i = 0; i < names.size(); ++i) description += (i ? "," : "") + names[i];
    description += "}";
    return CLI::Validator(
        [names](std::string& value) -> std::string {
            if (std::find(names.begin(), names.end(), value) != names.end()) return {};
            return "'" + printable(value) + "' is not one of " + joinChoices(names) + didYouMean(value, names);
        },
        description, "one of");
}

} // namespace shadelab::cli
