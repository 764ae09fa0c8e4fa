// What bench.json records of the run (core/process_info.h): the command line as a shell would
// take it back, and the date in ISO 8601 UTC.
#include <gtest/gtest.h>

#include <chrono>

#include "core/process_info.h"

namespace shadelab {
namespace {

TEST(ProcessInfo, TheCommandLineQuotesOnlyWhatAShellWouldSplitOrExpand) {
    EXPECT_EQ(shellCommandLine({"build/shadelab", "bench", "--quick", "--out", "out/bench",
                                "--sizes=320x240,640x480"}),
              "build/shadelab bench --quick --out out/bench --sizes=320x240,640x480");
    EXPECT_EQ(shellCommandLine({"shadelab", "render", "my model.gltf", "it's", "", "$HOME", "a*"}),
              "shadelab render 'my model.gltf' 'it'\\''s' '' '$HOME' 'a*'");
    // A control byte, a line break above all, would split the command into two lines: $'...'.
    EXPECT_EQ(shellCommandLine(
                  {"shadelab", "compare", "evil\n; touch PWNED #.gltf", "tab\there", "it's\x1b\\"}),
              "shadelab compare $'evil\\n; touch PWNED #.gltf' $'tab\\there' $'it\\'s\\x1b\\\\'");
    // This process's own: the test binary, as it was started.
    EXPECT_NE(thisCommandLine().find("shadelab_unit_core"), std::string::npos) << thisCommandLine();
}

TEST(ProcessInfo, TheDateIsIso8601InUtc) {
    using namespace std::chrono;
    EXPECT_EQ(utcTimestamp(system_clock::time_point{}), "1970-01-01T00:00:00Z");
    EXPECT_EQ(utcTimestamp(system_clock::time_point{seconds{1798509600}}), "2026-12-29T02:00:00Z");
}

} // namespace
} // namespace shadelab
