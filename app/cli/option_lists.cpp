#include "cli/option_lists.h"

#include <sstream>

#include "core/suggest.h"

namespace shadelab::cli {

namespace {
// How help shows the names: {a,b,c}.
std::string braced(const std::vector<std::string>& names) {
    std::string text = "{";
    for (std::size_t i = 0; i < names.size(); ++i)
        text += (i ? "," : "") + names[i];
    return text + "}";
}
} // namespace

CLI::Validator oneOf(std::vector<std::string> names) {
    const std::string description = braced(names);
    return CLI::Validator([names](std::string& value) { return notOneOf(value, names); },
                          description, "one of");
}

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ','))
        if (!item.empty()) items.push_back(item);
    return items;
}

} // namespace shadelab::cli
