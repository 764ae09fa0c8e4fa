// The parts of app/ in layers (docs/DESIGN.md, "Architecture"; app/CMakeLists.txt links them
// the same way): a part may include itself and the parts below it, never a part beside or
// above it. Every `#include "PART/..."` under app/ is read and checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "support/test_gltf.h" // TempDir

namespace shadelab {
namespace {
namespace fs = std::filesystem;

// The level of each part: a file may include a part of a lower level, or its own part. plot (the
// charts) needs only core: above it, below bench (and beside everything between).
const std::map<std::string, int>& layers() {
    static const std::map<std::string, int> levels = {
        {"core", 0},    {"scene", 1}, {"plot", 1},   {"shading", 2}, {"gpu", 3},    {"ref", 3},
        {"compare", 3}, {"exact", 4}, {"choice", 4}, {"render", 5},  {"viewer", 6}, {"bench", 6},
        {"suite", 6},   {"cli", 7},   {"tools", 7},  {"measure", 8},
    };
    return levels;
}

// "app/bench/bench_matrix.h:8: bench includes cli/backends.h (cli is not below bench)", one per
// offending line; a file in a folder that is no part, or an include of one, is reported too.
std::vector<std::string> layerViolations(const fs::path& appDir) {
    std::vector<std::string> violations;
    const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/([^"]+)\")");
    for (const auto& entry : fs::recursive_directory_iterator(appDir)) {
        const fs::path path = entry.path();
        if (!entry.is_regular_file() || (path.extension() != ".h" && path.extension() != ".cpp"))
            continue;
        const fs::path relative = fs::relative(path, appDir);
        const std::string part = relative.begin()->string();
        const std::string where = "app/" + relative.generic_string();
        const auto own = layers().find(part);
        if (own == layers().end()) {
            violations.push_back(where + ": the folder " + part + " is no part of the layers");
            continue;
        }
        std::ifstream in(path);
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            std::smatch match;
            if (!std::regex_search(line, match, include)) continue;
            const std::string used = match[1];
            const auto level = layers().find(used);
            const std::string at = where + ":" + std::to_string(number) + ": " + part +
                                   " includes " + used + "/" + match[2].str();
            if (level == layers().end())
                violations.push_back(at + " (" + used + " is no part of the layers)");
            else if (used != part && level->second >= own->second)
                violations.push_back(at + " (" + used + " is not below " + part + ")");
        }
    }
    return violations;
}

TEST(Layers, EveryIncludeUnderAppReachesOnlyDownward) {
    const std::vector<std::string> violations =
        layerViolations(fs::path(SHADELAB_SOURCE_DIR) / "app");
    std::string all;
    for (const std::string& v : violations)
        all += v + "\n";
    EXPECT_TRUE(violations.empty()) << all;
}

TEST(Layers, AnUpwardOrSidewaysIncludeIsNamedWithItsFileAndLine) {
    // The negative control: a tree with the bench reaching into cli (as bench_matrix.h did),
    // gpu into ref (siblings), core into scene and plot into bench, each named; downward
    // includes pass.
    test::TempDir dir;
    for (const char* folder : {"core", "bench", "gpu", "scene", "plot"})
        fs::create_directories(dir / folder);
    std::ofstream(dir / "bench/bench_matrix.h")
        << "#pragma once\n#include \"core/image.h\"\n#include \"cli/backends.h\"\n";
    std::ofstream(dir / "gpu/renderer.cpp")
        << "#include \"gpu/renderer.h\"\n  #  include \"ref/half.h\"\n#include <vector>\n";
    std::ofstream(dir / "core/image.h")
        << "// #include \"scene/scene.h\" is only a comment\n#include \"scene/scene.h\"\n";
    std::ofstream(dir / "scene/scene.cpp")
        << "#include \"core/image.h\"\n#include \"scene/scene.h\"\n";
    std::ofstream(dir / "plot/chart.cpp")
        << "#include \"core/image.h\"\n#include \"bench/bench_figures.h\"\n";
    std::ofstream(dir / "bench/bench_figures.cpp") << "#include \"plot/chart.h\"\n";
    std::vector<std::string> violations = layerViolations(dir.path());
    std::sort(violations.begin(), violations.end());
    const std::vector<std::string> expected = {
        "app/bench/bench_matrix.h:3: bench includes cli/backends.h (cli is not below bench)",
        "app/core/image.h:2: core includes scene/scene.h (scene is not below core)",
        "app/gpu/renderer.cpp:2: gpu includes ref/half.h (ref is not below gpu)",
        "app/plot/chart.cpp:2: plot includes bench/bench_figures.h (bench is not below plot)",
    };
    EXPECT_EQ(violations, expected);
}

} // namespace
} // namespace shadelab
