// The bench's shards (docs/usage.md, "The bench in shards"): whole groups per shard, the shard
// records in bench.json, the merge's refusals, the exact image files the shards share, and the
// report and the cost fit, which never compare two shards' frame times. No GL: the results are made
// here.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/bench_merge.h"
#include "bench/bench_report.h"
#include "bench/bench_table.h"
#include "bench/exact_file.h"
#include "core/error.h"
#include "support/error_message.h"
#include "support/test_gltf.h"

namespace shadelab::bench {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// Sphere at 8, 16, 32 and 64 segments and the plane at 1 and 2: six groups of cpu cells.
BenchConfig smallConfig() {
    BenchConfig config = quickConfig();
    config.scenes = {benchScene("sphere"), benchScene("plane")};
    config.scenes[0].tessellations = {8, 16, 32, 64};
    config.scenes[1].tessellations = {1, 2};
    config.modes = {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong};
    config.backends = {render::BackendKind::Cpu};
    config.precisions = {Precision::Highp};
    config.sizes = {{8, 6}};
    for (BenchScene& scene : config.scenes)
        scene.sizes.clear();
    config.budgets.clear();
    return config;
}

BenchPlan planOf(Shard shard, std::optional<std::map<std::string, double>> seconds = std::nullopt) {
    BenchPlan plan;
    plan.shard = shard;
    plan.groupSeconds = std::move(seconds);
    return plan;
}

// A run of `shard` as runBench would record it, its numbers made up: the error falls with
// the tessellation (Gouraud's faster than Phong's), each row's frame time is `msScale` times
// its triangles' worth.
BenchResults madeUpRun(const BenchConfig& config, Shard shard, double msScale = 1.0) {
    BenchResults results;
    results.config = config;
    results.provenance = {.version = "0.1.0",
                          .commit = fmt::format("c{}", shard.index),
                          .date = fmt::format("day {}", shard.index),
                          .commandLine = fmt::format("shadelab bench --shard {}", shard.text()),
                          .machine = fmt::format("machine {}", shard.index),
                          .drivers = {{"cpu", "reference"}}};
    ShardRecord record;
    record.shard = shard;
    const std::vector<BenchGroup> groups = benchGroups(config);
    for (std::size_t i : groupsOfShard(groups, planOf(shard))) {
        record.groups.push_back(groups[i]);
        record.groupSeconds.push_back(1.0 + static_cast<double>(i));
    }
    for (const BenchCell& cell : expandMatrix(config)) {
        if (std::find(record.groups.begin(), record.groups.end(), groupOf(cell)) ==
            record.groups.end())
            continue;
        BenchRow row;
        row.cell = cell;
        row.triangles = static_cast<std::size_t>(cell.tessellation * cell.tessellation);
        row.coveredPixels = 20;
        const double error = 40.0 / cell.tessellation;
        row.accuracy.rmse = cell.mode == ShadingMode::Phong     ? error
                            : cell.mode == ShadingMode::Gouraud ? 2.5 * error
                                                                : 4 * error;
        row.accuracy.highlightRmse = row.accuracy.rmse;
        row.accuracy.footprintPixels = 30;
        row.timing.medianMs = msScale * (0.5 + 0.01 * static_cast<double>(row.triangles) +
                                         (cell.mode == ShadingMode::Phong ? 1.0 : 0.0));
        row.timing.q1Ms = row.timing.q3Ms = row.timing.medianMs;
        row.timing.framesMs = {row.timing.medianMs};
        results.rows.push_back(row);
    }
    for (const BenchScene& scene : config.scenes)
        if (std::any_of(record.groups.begin(), record.groups.end(),
                        [&](const BenchGroup& g) { return g.scene == scene.name; }))
            results.exactImages.push_back({scene.name, {8, 6}, 1, {}, 0.5});
    results.totalSeconds = 3.0;
    record.provenance = results.provenance;
    record.totalSeconds = results.totalSeconds;
    results.shards.push_back(record);
    return results;
}

// A folder of its own (test::TempDir: a fresh name each, so runs side by side never share one)
// to write bench.json files into.
struct Folder {
    test::TempDir dir;
    const fs::path& path = dir.path();
    fs::path write(const std::string& name, const json& document) const {
        std::ofstream(path / name) << document.dump();
        return path / name;
    }
    fs::path write(const std::string& name, const BenchResults& results) const {
        return write(name, jsonDocument(results));
    }
};

std::string refusal(const std::vector<fs::path>& files) {
    return test::errorMessageOf([&] { mergeShards(files); });
}

TEST(BenchShards, AShardIsASetOfWholeGroupsAndTheShardsCoverTheMatrixOnce) {
    const BenchConfig config = smallConfig();
    const std::vector<BenchGroup> groups = benchGroups(config);
    ASSERT_EQ(groups.size(), 6u);
    EXPECT_EQ(groups.front().text(), "sphere:8");
    EXPECT_EQ(groups.back().text(), "plane:2");
    for (const int n : {1, 2, 3, 4, 6, 7}) {
        std::map<std::string, int> owners;
        for (int k = 1; k <= n; ++k) {
            const auto mine = groupsOfShard(groups, planOf({k, n}));
            EXPECT_EQ(mine, groupsOfShard(groups, planOf({k, n}))); // deterministic
            for (std::size_t i : mine)
                ++owners[groups[i].text()];
        }
        EXPECT_EQ(owners.size(), groups.size()) << n;
        for (const auto& [group, count] : owners)
            EXPECT_EQ(count, 1) << group << " of " << n << " shards";
    }
    // The rows of a shard's run are its groups' cells only, whole: every size, mode and backend.
    const BenchResults run = madeUpRun(config, {2, 3});
    for (const BenchRow& row : run.rows)
        EXPECT_NE(
            std::find(run.shards[0].groups.begin(), run.shards[0].groups.end(), groupOf(row.cell)),
            run.shards[0].groups.end());
    std::size_t cells = 0;
    for (const BenchCell& cell : expandMatrix(config))
        cells +=
            std::count(run.shards[0].groups.begin(), run.shards[0].groups.end(), groupOf(cell));
    EXPECT_EQ(run.rows.size(), cells);
    EXPECT_GT(cells, run.shards[0].groups.size());
}

TEST(BenchShards, DurationsDealTheCostliestGroupsFirst) {
    const std::vector<BenchGroup> groups = benchGroups(smallConfig());
    // sphere:64 costs as much as all the rest together: alone in its shard.
    const std::map<std::string, double> seconds{{"sphere:8", 1},  {"sphere:16", 2},
                                                {"sphere:32", 3}, {"sphere:64", 10},
                                                {"plane:1", 2},   {"plane:2", 2}};
    const BenchPlan first = planOf({1, 2}, seconds), second = planOf({2, 2}, seconds);
    EXPECT_EQ(groupsOfShard(groups, first), (std::vector<std::size_t>{3}));
    EXPECT_EQ(groupsOfShard(groups, second), (std::vector<std::size_t>{0, 1, 2, 4, 5}));
    // A group the earlier run lacks counts as the median of those it has.
    std::map<std::string, double> partial = seconds;
    partial.erase("plane:2");
    EXPECT_EQ(groupsOfShard(groups, planOf({1, 2}, partial)).size() +
                  groupsOfShard(groups, planOf({2, 2}, partial)).size(),
              groups.size());
}

TEST(BenchShards, ShardRecordsSurviveBenchJsonAndNameEachRowsShard) {
    const BenchResults run = madeUpRun(smallConfig(), {2, 3});
    const BenchResults again = resultsFromJson(jsonDocument(run));
    ASSERT_EQ(again.shards.size(), 1u);
    EXPECT_EQ(again.shards[0].shard, (Shard{2, 3}));
    EXPECT_EQ(again.shards[0].groups, run.shards[0].groups);
    EXPECT_EQ(again.shards[0].groupSeconds, run.shards[0].groupSeconds);
    EXPECT_EQ(again.shards[0].provenance.machine, "machine 2");
    EXPECT_TRUE(again.isPartial());
    // A row of a group no shard measured is refused, naming it.
    json edited = jsonDocument(run);
    edited["shards"][0]["groups"].erase(0);
    edited["shards"][0]["groups"].push_back({{"group", "plane:7"}, {"seconds", 1}});
    EXPECT_THROW(resultsFromJson(edited), Error); // plane:7 is not a group of the matrix
    edited["shards"][0]["groups"].erase(edited["shards"][0]["groups"].size() - 1);
    try {
        resultsFromJson(edited);
        ADD_FAILURE() << "a row of a group no shard measured was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("which no shard measured"), std::string::npos)
            << e.what();
    }
}

TEST(BenchShards, AMatrixTooLargeToExpandIsRefusedNotExpanded) {
    const BenchConfig config = smallConfig();
    EXPECT_EQ(matrixCellCount(config), static_cast<double>(expandMatrix(config).size()));
    BenchConfig withAuto = quickConfig();
    EXPECT_EQ(matrixCellCount(withAuto), static_cast<double>(expandMatrix(withAuto).size()));
    EXPECT_EQ(matrixCellCount(fullConfig()),
              static_cast<double>(expandMatrix(fullConfig()).size()));
    // A stranger's bench.json: each cell holds its scene (with its ladder), so 100,000
    // tessellations would be 10^10 numbers to expand; and many short lists multiply out.
    const auto refusal = [](json document) -> std::string {
        return test::errorMessageOf([&] { resultsFromJson(document); });
    };
    const json fine = jsonDocument(madeUpRun(config, {1, 1}));
    EXPECT_EQ(refusal(fine), "");
    json longLadder = fine;
    std::vector<int> ladder(100'000);
    for (std::size_t i = 0; i < ladder.size(); ++i)
        ladder[i] = 8 + static_cast<int>(i);
    longLadder["config"]["scenes"][0]["tessellations"] = ladder;
    EXPECT_NE(refusal(longLadder).find("the sphere has 100000 tessellations, more than the 256"),
              std::string::npos)
        << refusal(longLadder);
    json manySizes = fine;
    std::vector<std::string> sizes(65);
    for (std::size_t i = 0; i < sizes.size(); ++i)
        sizes[i] = fmt::format("{}x8", 8 + i);
    manySizes["config"]["scenes"][0]["sizes"] = sizes;
    EXPECT_NE(refusal(manySizes).find("65 sizes, more than the 64"), std::string::npos)
        << refusal(manySizes);
    json wide = fine; // 256 tessellations x 64 sizes x 9 budgets... past 100,000 cells
    std::vector<int> ladder256(256);
    for (std::size_t i = 0; i < ladder256.size(); ++i)
        ladder256[i] = 8 + static_cast<int>(i);
    std::vector<std::string> sizes64(64);
    for (std::size_t i = 0; i < sizes64.size(); ++i)
        sizes64[i] = fmt::format("{}x8", 8 + i);
    wide["config"]["scenes"][0]["tessellations"] = ladder256;
    wide["config"]["scenes"][0]["sizes"] = sizes64;
    wide["config"]["scenes"][0]["light_counts"] = std::vector<int>{1, 2, 3, 4};
    EXPECT_NE(refusal(wide).find("cells, more than the 100,000 a bench measures"),
              std::string::npos)
        << refusal(wide);
}

TEST(BenchShards, TheMergeIsEveryShardsRowsInTheMatrixOrderEachWithItsMachine) {
    const BenchConfig config = smallConfig();
    Folder folder;
    std::vector<fs::path> files;
    for (int k = 3; k >= 1; --k)
        files.push_back(folder.write(fmt::format("s{}.json", k), madeUpRun(config, {k, 3})));
    const BenchResults merged = mergeShards(files);
    ASSERT_EQ(merged.shards.size(), 3u);
    EXPECT_FALSE(merged.isPartial());
    const std::vector<BenchCell> cells = expandMatrix(config);
    ASSERT_EQ(merged.rows.size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
        EXPECT_EQ(merged.rows[i].cell.label(), cells[i].label());
        const ShardRecord* by = merged.measuredBy(merged.rows[i]);
        ASSERT_NE(by, nullptr);
        EXPECT_NE(std::find(by->groups.begin(), by->groups.end(), groupOf(cells[i])),
                  by->groups.end())
            << cells[i].label();
    }
    // bench.csv: each row's provenance columns are its shard's.
    const std::string csv = csvText(merged);
    for (int k = 1; k <= 3; ++k)
        EXPECT_NE(csv.find(fmt::format("machine {}", k)), std::string::npos) << k;
    // The merged file reads back as it was, and in another order merges to the same rows.
    const BenchResults again = resultsFromJson(jsonDocument(merged));
    EXPECT_EQ(jsonDocument(again)["rows"], jsonDocument(merged)["rows"]);
    EXPECT_EQ(jsonDocument(again)["shards"], jsonDocument(merged)["shards"]);
    std::reverse(files.begin(), files.end());
    EXPECT_EQ(jsonDocument(mergeShards(files))["rows"], jsonDocument(merged)["rows"]);
    // A merged file is not a shard to merge again.
    const fs::path twice = folder.write("merged.json", merged);
    EXPECT_NE(refusal({twice}).find("is a merge of 3 shards already"), std::string::npos)
        << refusal({twice});
}

TEST(BenchShards, TheMergeRefusesMissingDuplicatedForeignAndTruncatedShards) {
    const BenchConfig config = smallConfig();
    Folder folder;
    const fs::path s1 = folder.write("s1.json", madeUpRun(config, {1, 3}));
    const fs::path s2 = folder.write("s2.json", madeUpRun(config, {2, 3}));
    const fs::path s3 = folder.write("s3.json", madeUpRun(config, {3, 3}));
    const auto expectRefused = [&](const std::vector<fs::path>& files, const std::string& text) {
        const std::string message = refusal(files);
        EXPECT_NE(message.find(text), std::string::npos)
            << "'" << message << "' does not say '" << text << "'";
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    };
    expectRefused({s1, s2}, "shard 3/3 is missing");
    expectRefused({s1}, "shards 2/3, 3/3 are missing");
    expectRefused({s1, s2, s2, s3}, "shard 2/3 is given twice");
    // Another matrix: a setting differs, and is named.
    BenchConfig other = config;
    other.frames = config.frames + 1;
    expectRefused({s1, folder.write("foreign.json", madeUpRun(other, {2, 3})), s3},
                  fmt::format("another matrix than {} (frames {} against {})", s1.string(),
                              config.frames, other.frames));
    // Another split.
    expectRefused({s1, folder.write("whole.json", madeUpRun(config, {1, 1}))}, "of another split");
    // Another kind of split, though the groups fit.
    json relabelled = jsonDocument(madeUpRun(config, {2, 3}));
    relabelled["shards"][0]["split"] = "durations";
    expectRefused({s1, folder.write("relabelled.json", relabelled), s3},
                  "shard 2/3 was cut by durations");
    // A row lost, and a row too many.
    json cut = jsonDocument(madeUpRun(config, {2, 3}));
    const std::size_t rows = cut["rows"].size();
    cut["rows"].erase(rows - 1);
    expectRefused(
        {s1, folder.write("cut.json", cut), s3},
        fmt::format("holds {} rows where its groups have {} cells (no row for", rows - 1, rows));
    json doubled = jsonDocument(madeUpRun(config, {2, 3}));
    doubled["rows"].push_back(doubled["rows"][0]);
    expectRefused({s1, folder.write("doubled.json", doubled), s3}, "is there twice");
    // A group in two shards: shards cut by different --durations files.
    json moved = jsonDocument(madeUpRun(config, {2, 3}));
    const json one = jsonDocument(madeUpRun(config, {1, 3}));
    moved["shards"][0]["groups"].push_back(one["shards"][0]["groups"][0]);
    for (const json& row : one["rows"])
        if (fmt::format("{}:{}", row["scene"].get<std::string>(), row["tessellation"].get<int>()) ==
            one["shards"][0]["groups"][0]["group"].get<std::string>())
            moved["rows"].push_back(row);
    expectRefused({s1, folder.write("moved.json", moved), s3}, "is in shard 1/3 and in shard 2/3");
    // Not a bench.json at all, cut short, or from before shards.
    std::ofstream(folder.path / "short.json")
        << jsonDocument(madeUpRun(config, {2, 3})).dump().substr(0, 300);
    expectRefused({s1, folder.path / "short.json", s3}, "short.json: not a bench.json");
    json old = jsonDocument(madeUpRun(config, {2, 3}));
    old.erase("shards");
    expectRefused({s1, folder.write("old.json", old), s3}, "has no shard record");
    expectRefused({folder.path / "absent.json"}, "absent.json");
    // The three, as given: merged.
    EXPECT_EQ(refusal({s2, s3, s1}), "");
}

TEST(BenchShards, TheReportComparesFrameTimesWithinAShardOnly) {
    const BenchConfig config = smallConfig();
    // One shard measured the sphere's groups together: Gouraud's frame against Phong's is given.
    const BenchResults whole = madeUpRun(config, {1, 1});
    const std::string one = markdownReport(whole, "out", "out/report.md");
    EXPECT_NE(one.find("ms a frame against Phong's"), std::string::npos) << one;
    EXPECT_EQ(one.find("Measured in"), std::string::npos);
    // The same numbers from shards on machines that differ by 3x: no time of one shard is set
    // against another's, and each row names its shard.
    Folder folder;
    std::vector<fs::path> files;
    for (int k = 1; k <= 3; ++k)
        files.push_back(folder.write(fmt::format("s{}.json", k), madeUpRun(config, {k, 3}, k)));
    const BenchResults merged = mergeShards(files);
    const BenchRow* phong = findRow(merged, "sphere", ShadingMode::Phong, 8,
                                    render::BackendKind::Cpu, Precision::Highp, {8, 6});
    const BenchRow* gouraud = findRow(merged, "sphere", ShadingMode::Gouraud, 16,
                                      render::BackendKind::Cpu, Precision::Highp, {8, 6});
    ASSERT_TRUE(phong && gouraud);
    ASSERT_FALSE(merged.sameMeasurement(*phong, *gouraud))
        << "the made-up split put sphere:8 and sphere:16 together";
    const std::string report = markdownReport(merged, "out", "out/report.md");
    EXPECT_EQ(report.find("ms a frame against Phong's"), std::string::npos) << report;
    EXPECT_NE(report.find("frame times not compared: measured in different shards"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("Measured in 3 shards"), std::string::npos) << report;
    for (int k = 1; k <= 3; ++k)
        EXPECT_NE(report.find(fmt::format("| {}/3 | machine {} |", k, k)), std::string::npos) << k;
    EXPECT_NE(report.find("| shard |\n"), std::string::npos) << report; // the scene tables' column
}

TEST(BenchShards, AnExactImageFileReadsBackAndRefusesAnythingElse) {
    Folder folder;
    const BenchConfig config = smallConfig();
    ExactImage image{"sphere", {5, 3}, 2, {}, 0.0};
    image.result.color = Image(5, 3, {1, 2, 3, 4});
    image.result.color.set(4, 2, {250, 128, 7, 255});
    for (int i = 0; i < 15; ++i) {
        image.result.coverage.push_back(static_cast<float>(i) / 14.0f);
        image.result.specular.push_back(0.1f * static_cast<float>(i) + 1e-7f);
    }
    const ExactKey key = exactKeyOf(image, config);
    EXPECT_EQ(exactFileName(key), "sphere-5x3-2lights.exact");
    EXPECT_FALSE(readExactFile(folder.path, key)); // none yet
    const std::string bytes = encodeExactFile(key, image.result);
    std::ofstream(folder.path / exactFileName(key), std::ios::binary) << bytes;
    const auto back = readExactFile(folder.path, key);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->color, image.result.color);
    EXPECT_EQ(back->coverage, image.result.coverage); // bit for bit
    EXPECT_EQ(back->specular, image.result.specular);

    const auto refused = [&](const std::string& content, const ExactKey& wanted) -> std::string {
        std::ofstream(folder.path / exactFileName(wanted), std::ios::binary | std::ios::trunc)
            << content;
        return test::errorMessageOf([&] { readExactFile(folder.path, wanted); });
    };
    ExactKey otherSamples = key;
    otherSamples.samples = key.samples + 1;
    EXPECT_NE(refused(bytes, otherSamples)
                  .find(fmt::format("computed for samples {}, this run needs {}", key.samples,
                                    otherSamples.samples)),
              std::string::npos);
    ExactKey otherBuild = key;
    otherBuild.build = "0.0.1 other";
    EXPECT_NE(refused(bytes, otherBuild).find("computed for build"), std::string::npos);
    EXPECT_NE(refused(bytes.substr(0, bytes.size() - 1), key).find("cut short or padded"),
              std::string::npos);
    EXPECT_NE(refused(bytes + "x", key).find("cut short or padded"), std::string::npos);
    EXPECT_NE(refused("P6\n5 3\n255\n", key).find("not an exact image file"), std::string::npos);
    EXPECT_NE(refused(bytes.substr(0, 30), key).find("cut short in its header"), std::string::npos);
    // Values no exact image holds: a coverage above 1, a NaN specular weighting.
    exact::ExactResult bad = image.result;
    bad.coverage[3] = 1.5f;
    EXPECT_NE(refused(encodeExactFile(key, bad), key).find("pixel 3 has coverage 1.5"),
              std::string::npos);
    bad = image.result;
    bad.specular[7] = std::nanf("");
    EXPECT_NE(refused(encodeExactFile(key, bad), key).find("pixel 7 has specular weighting"),
              std::string::npos);
}

} // namespace
} // namespace shadelab::bench
