#include "cli/choices.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/suggest.h"
#include "core/text.h"
#include "render/backend.h"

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
        [names](std::string& value) -> std::string {
            if (std::find(names.begin(), names.end(), value) != names.end()) return {};
            return fmt::format("'{}' is not one of {}{}", printable(value), joinChoices(names), didYouMean(value, names));
        },
        description, "one of");
}

CLI::Validator backendName() {
    return CLI::Validator([](std::string& value) { return render::backendNameProblem(value); },
                          braced(render::backendNames()), "backend");
}

} // namespace shadelab::cli
