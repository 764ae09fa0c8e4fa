// Reading and writing inside folders a stranger wrote (core/inside.h, FileSet::stageInside), a
// stranger's JSON (core/json_read.h) and CSV (core/csv.h): nothing outside is read or written,
// and every refusal names the file and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/atomic_write.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/inside.h"
#include "core/json_read.h"
#include "support/error_message.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;

class Inside : public ::testing::Test {
protected:
    void SetUp() override {
        char pattern[] = "/tmp/shadelab-inside-XXXXXX";
        root_ = ::mkdtemp(pattern);
        fs::create_directories(root_ / "shard/heatmaps");
        fs::create_directories(root_ / "outside");
        write(root_ / "outside/secret", "secret");
        write(root_ / "shard/heatmaps/a.png", "png");
    }
    void TearDown() override { fs::remove_all(root_); }
    static void write(const fs::path& path, const std::string& text) {
        std::ofstream(path) << text;
    }
    static std::string read(const fs::path& path) {
        std::ifstream in(path);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }
    template <typename F> static std::string refusal(F f) { return test::errorMessageOf(f); }
    fs::path root_;
};

TEST(InsidePaths, OnlyPlainRelativePathsStayInside) {
    for (const char* good : {"a", "heatmaps/a/b.png", ".hidden", "a..b"})
        EXPECT_EQ(insideProblem(good), "") << good;
    EXPECT_EQ(insideProblem(""), "is empty");
    EXPECT_EQ(insideProblem("/etc/passwd"), "is absolute");
    EXPECT_EQ(insideProblem("heatmaps/../../x"), "leaves its folder (..)");
    EXPECT_EQ(insideProblem(".."), "leaves its folder (..)");
    EXPECT_NE(insideProblem("a//b"), "");
    EXPECT_NE(insideProblem("a/./b"), "");
    EXPECT_NE(insideProblem("a/"), "");
    EXPECT_EQ(insideProblem(std::string("a\0b", 3)), "holds a NUL byte");
}

TEST_F(Inside, AFileIsReadThroughNoLinkAndItsProblemsNamed) {
    EXPECT_EQ(readFileInside(root_ / "shard", "heatmaps/a.png", 100, "a"),
              (std::vector<std::uint8_t>{'p', 'n', 'g'}));
    EXPECT_EQ(entryInside(root_ / "shard", "heatmaps/a.png", "a"), EntryKind::RegularFile);
    EXPECT_EQ(entryInside(root_ / "shard", "heatmaps", "a"), EntryKind::Folder);
    EXPECT_EQ(entryInside(root_ / "shard", "nothing/here", "a"), EntryKind::Missing);
    EXPECT_EQ(entryInside(root_ / "no-such-folder", "x", "a"), EntryKind::Missing);
    EXPECT_FALSE(readFileInsideIfThere(root_ / "shard", "heatmaps/b.png", 100, "b"));
    // A link anywhere on the way is refused, even one that stays inside.
    fs::create_directory_symlink(root_ / "outside", root_ / "shard/logs");
    fs::create_symlink(root_ / "outside/secret", root_ / "shard/heatmaps/link.png");
    fs::create_symlink("a.png", root_ / "shard/heatmaps/near.png");
    EXPECT_EQ(entryInside(root_ / "shard", "logs/secret", "x"), EntryKind::Link);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "logs/secret", 100, "logs");
              }).find("logs is a symbolic link: shadelab follows no link inside"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "heatmaps/link.png", 100, "l");
              }).find("heatmaps/link.png is a symbolic link"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "heatmaps/near.png", 100, "n");
              }).find("is a symbolic link"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "heatmaps/../../outside/secret", 100, "d");
              }).find("leaves its folder"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "heatmaps/a.png", 2, "big");
              }).find("3 bytes is more than"),
              std::string::npos);
    ASSERT_EQ(::mkfifo((root_ / "shard/fifo").c_str(), 0600), 0);
    EXPECT_NE(refusal([&] {
                  readFileInside(root_ / "shard", "fifo", 100, "fifo");
              }).find("is a FIFO, not a regular file"),
              std::string::npos);
    // The folder itself is the user's: a link to it is followed.
    fs::create_directory_symlink(root_ / "shard", root_ / "shard-link");
    EXPECT_EQ(readFileInside(root_ / "shard-link", "heatmaps/a.png", 100, "a").size(), 3u);
}

TEST_F(Inside, WritesReplaceTheLinksTheyMeetAndNeverWriteThroughThem) {
    const fs::path out = root_ / "out";
    fs::create_directories(out);
    fs::create_directory_symlink(root_ / "outside", out / "heatmaps"); // a folder's place
    fs::create_symlink(root_ / "outside/secret", out / "results.csv"); // a file's place
    fs::create_symlink(root_ / "outside/created", out / "report.md");  // dangling
    FileSet files;
    files.stageInside(out, "heatmaps/a/b.png", std::string_view("heat"));
    files.stageInside(out, "results.csv", std::string_view("rows"));
    files.stageInside(out, "report.md", std::string_view("report"));
    files.commit();
    EXPECT_EQ(read(root_ / "outside/secret"), "secret");
    EXPECT_FALSE(fs::exists(root_ / "outside/created"));
    EXPECT_FALSE(fs::exists(root_ / "outside/a"));
    EXPECT_FALSE(fs::is_symlink(out / "heatmaps"));
    EXPECT_EQ(read(out / "heatmaps/a/b.png"), "heat");
    EXPECT_FALSE(fs::is_symlink(out / "results.csv"));
    EXPECT_EQ(read(out / "results.csv"), "rows");
    EXPECT_EQ(read(out / "report.md"), "report");
    // A name that leaves --out is refused before anything is written.
    EXPECT_NE(refusal([&] {
                  writeFileInside(out, "../outside/secret", std::string_view("x"));
              }).find("leaves its folder"),
              std::string::npos);
    EXPECT_EQ(read(root_ / "outside/secret"), "secret");
    // removeLinkInside takes a link away, and leaves a file alone.
    fs::create_symlink(root_ / "outside/secret", out / "failures.csv");
    EXPECT_TRUE(removeLinkInside(out, "failures.csv"));
    EXPECT_FALSE(fs::exists(fs::symlink_status(out / "failures.csv")));
    EXPECT_FALSE(removeLinkInside(out, "results.csv"));
    EXPECT_TRUE(fs::exists(out / "results.csv"));
}

TEST(StrangerJson, DepthIsBoundedAndEveryValueCheckedWithItsKeyNamed) {
    EXPECT_EQ(jsonNestingDepth(R"({"a": [1, {"b": "[[[[{{"}], "c": "\"[" })"), 3u);
    EXPECT_EQ(jsonNestingDepth(std::string(100000, '[') + std::string(100000, ']')), 100000u);
    const auto refusal = [](auto f) { return test::errorMessageOf(f); };
    EXPECT_NE(refusal([] {
                  parseStrangerJson(std::string(40, '[') + std::string(40, ']'), 16, "run.json");
              }).find("run.json: its JSON nests 40 levels deep, more than the 16"),
              std::string::npos);
    EXPECT_NE(refusal([] { parseStrangerJson("{", 16, "run.json"); }).find("run.json: not JSON"),
              std::string::npos);
    const nlohmann::json j = parseStrangerJson(
        R"({"n": -1, "big": 18446744073709551615, "s": "x", "f": 1.5, "a": [1, 2, 3]})", 4, "f");
    EXPECT_NE(refusal([&] {
                  jsonInteger(j, "n", "f", 0, 10);
              }).find("f: \"n\": -1 is not a whole number from 0 to 10"),
              std::string::npos);
    EXPECT_NE(refusal([&] { jsonInteger(j, "big", "f", 0, 1000); }).find("is more than 1000"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  jsonInteger(j, "s", "f", 0, 10);
              }).find("\"s\": is a string, not a whole number"),
              std::string::npos);
    EXPECT_NE(
        refusal([&] { jsonInteger(j, "f", "f", 0, 10); }).find("is a number, not a whole number"),
        std::string::npos);
    EXPECT_NE(refusal([&] { jsonString(j, "n", "f"); }).find("\"n\": is an integer, not a string"),
              std::string::npos);
    EXPECT_NE(refusal([&] { jsonArray(j, "a", "f", 2); }).find("3 elements, more than 2"),
              std::string::npos);
    EXPECT_NE(refusal([&] { jsonNumber(j, "missing", "f", 0, 1); }).find("f: no \"missing\""),
              std::string::npos);
    EXPECT_EQ(jsonInteger(j, "n", "f", -5, 5), -1);
    EXPECT_EQ(jsonString(j, "s", "f"), "x");
}

TEST(StrangerCsv, RecordsAreReadOneAtATimeWithTheirFieldsBounded) {
    // 1 Mi blank lines: as many empty records, each read and dropped.
    const std::string blank(1u << 20, '\n');
    CsvReader reader(blank, 4, "blank.csv");
    std::size_t records = 0;
    while (reader.next())
        ++records;
    EXPECT_EQ(records, blank.size());
    const std::string commas(1000, ',');
    CsvReader wide(commas, 64, "commas.csv");
    try {
        wide.next();
        ADD_FAILURE() << "1,001 fields read";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "commas.csv:1: more than 64 fields in a record");
    }
    CsvReader bom("\xEF\xBB\xBF"
                  "case,status\n",
                  4, "bom.csv");
    ASSERT_TRUE(bom.next());
    EXPECT_EQ(bom.fields(), (std::vector<std::string>{"case", "status"}));
}

} // namespace
} // namespace shadelab
