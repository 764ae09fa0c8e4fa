#pragma once
// The names in a folder, for tests that check what a write left behind.
#include <filesystem>
#include <set>
#include <string>

namespace shadelab::test_support {

inline std::set<std::string> entriesOf(const std::filesystem::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        names.insert(entry.path().filename().string());
    return names;
}

} // namespace shadelab::test_support
