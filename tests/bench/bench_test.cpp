// The bench label: checks on the output of `shadelab bench --quick` (written by the
// bench_quick fixture into SHADELAB_BENCH_DIR): the files a user gets, the orderings the
// lecture predicts, and that the exact image is deterministic. Never a time.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "bench/bench_checks.h"
#include "bench/bench_matrix.h"
#include "bench/bench_table.h"
#include "core/build_info.h"
#include "core/error.h"
#include "core/image_io.h"
#include "exact/exact_renderer.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;
using bench_checks::Json;

fs::path benchDir() {
    const char* dir = std::getenv("SHADELAB_BENCH_DIR");
    return dir ? fs::path(dir) : fs::path("bench-quick");
}

const Json& benchJson() {
    static const Json document = [] {
        std::ifstream in(benchDir() / "bench.json");
        if (!in) throw std::runtime_error("no bench.json in " + benchDir().string());
        return Json::parse(in);
    }();
    return document;
}

std::string readText(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

TEST(BenchOutput, CsvHasTheNamedColumnsAndOneRowPerCell) {
    const std::string csv = readText(benchDir() / "bench.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    for (const char* column : {"scene", "mode", "tessellation", "backend", "precision", "width",
                               "height", "frame_ms_median", "rmse", "max_error"})
        EXPECT_NE((',' + header + ',').find(std::string(",") + column + ","), std::string::npos)
            << column;
    std::size_t lines = 0;
    for (char c : csv)
        lines += c == '\n';
    EXPECT_EQ(lines - 1, benchJson().at("rows").size());
    EXPECT_EQ(benchJson().at("rows").size(), bench::expandMatrix(bench::quickConfig()).size());
    // The JSON's columns are the CSV's, in order, then the provenance columns.
    std::vector<std::string> names;
    for (const Json& column : benchJson().at("columns"))
        names.push_back(column.at("name").get<std::string>());
    const std::string jsonHeader = fmt::format("{}", fmt::join(names, ","));
    EXPECT_EQ(header, jsonHeader + ",shadelab_version,commit,date,command_line,machine,driver");
}

// One CSV record's fields (RFC 4180: quoted fields, doubled quotes; no line breaks here).
std::vector<std::string> csvFields(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
            fields.back() += '"', ++i;
        else if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            fields.emplace_back();
        else
            fields.back() += c;
    }
    return fields;
}

// Where the results came from: the version, commit, date, command line, machine and drivers,
// in the JSON once and in every CSV row (the driver: the row's backend's).
TEST(BenchOutput, BothFilesSayWhereTheyCameFrom) {
    const Json& p = benchJson().at("provenance");
    EXPECT_EQ(p.at("shadelab_version").get<std::string>(), shadelabVersion());
    EXPECT_EQ(p.at("commit").get<std::string>(), shadelabCommit());
    EXPECT_TRUE(std::regex_match(p.at("date").get<std::string>(),
                                 std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
        << p.at("date");
    const std::string command = p.at("command_line").get<std::string>();
    EXPECT_NE(command.find(" bench --quick"), std::string::npos)
        << command; // the fixture's command
    EXPECT_NE(p.at("machine").get<std::string>().find("hardware threads"), std::string::npos)
        << p.dump();
    const auto drivers = p.at("drivers").get<std::map<std::string, std::string>>();
    ASSERT_TRUE(drivers.contains("egl")) << p.dump();
    EXPECT_NE(drivers.at("egl").find("Mesa"), std::string::npos) << drivers.at("egl");
    ASSERT_TRUE(drivers.contains("cpu")) << p.dump();

    std::istringstream csv(readText(benchDir() / "bench.csv"));
    std::string line;
    std::getline(csv, line);
    const std::vector<std::string> header = csvFields(line);
    const auto column = [&](const std::string& name) {
        return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                        header.begin());
    };
    std::size_t rows = 0;
    while (std::getline(csv, line)) {
        const std::vector<std::string> fields = csvFields(line);
        ASSERT_EQ(fields.size(), header.size()) << line;
        EXPECT_EQ(fields[column("shadelab_version")], shadelabVersion());
        EXPECT_EQ(fields[column("commit")], shadelabCommit());
        EXPECT_EQ(fields[column("date")], p.at("date").get<std::string>());
        EXPECT_EQ(fields[column("command_line")], command);
        EXPECT_EQ(fields[column("machine")], p.at("machine").get<std::string>());
        EXPECT_EQ(fields[column("driver")], drivers.at(fields[column("backend")])) << line;
        ++rows;
    }
    EXPECT_EQ(rows, benchJson().at("rows").size());
}

TEST(BenchOutput, EveryCellWasTimedAndMeasured) {
    for (const Json& row : benchJson().at("rows")) {
        EXPECT_GT(row.at("frames").get<int>(), 0) << row.dump();
        EXPECT_GT(row.at("frame_ms_median").get<double>(), 0.0) << row.dump();
        EXPECT_LE(row.at("frame_ms_q1").get<double>(), row.at("frame_ms_median").get<double>());
        EXPECT_LE(row.at("frame_ms_median").get<double>(), row.at("frame_ms_q3").get<double>());
        EXPECT_GT(row.at("covered_pixels").get<long long>(), 0) << row.dump();
        EXPECT_GE(row.at("max_error").get<double>(), row.at("p99_error").get<double>());
    }
}

TEST(BenchOutput, PicturesAreWhole) {
    for (const char* name :
         {"pareto.png", "backends.png", "perspective.png", "lights.png", "contact-sheet.png",
          "exact/sphere-320x240.png", "exact/plane-320x240.png", "exact/facet-320x240.png",
          "exact/lights-320x240.png", "exact/lights-320x240-4lights.png"}) {
        const Image image = readImage(benchDir() / name);
        EXPECT_GT(image.width(), 100) << name;
        EXPECT_GT(image.height(), 100) << name;
    }
}

// `bench --from` reads the results back: written again, every row, column and config entry
// is what the run wrote.
TEST(BenchOutput, TheJsonReadsBackToTheSameResults) {
    const bench::BenchResults again = bench::resultsFromJson(benchJson());
    const Json rewritten = bench::jsonDocument(again);
    EXPECT_EQ(rewritten.at("rows"), benchJson().at("rows"));
    EXPECT_EQ(rewritten.at("config"), benchJson().at("config"));
    EXPECT_EQ(rewritten.at("exact_images"), benchJson().at("exact_images"));
    EXPECT_EQ(rewritten.at("provenance"), benchJson().at("provenance"));
    // A bench.json from before provenance still reads: its drivers and machine.
    Json older = benchJson();
    older.erase("provenance");
    older["backends"] = benchJson().at("provenance").at("drivers");
    older["machine"] = "an older machine";
    const bench::BenchResults old = bench::resultsFromJson(older);
    EXPECT_EQ(old.provenance.machine, "an older machine");
    EXPECT_EQ(old.provenance.drivers.size(), benchJson().at("provenance").at("drivers").size());
    EXPECT_EQ(old.provenance.commandLine, "");
    // And a broken file names what is wrong.
    Json broken = benchJson();
    broken["rows"][3].erase("rmse");
    try {
        bench::resultsFromJson(broken);
        ADD_FAILURE() << "a row without rmse was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("rows[3]: no \"rmse\""), std::string::npos)
            << e.what();
    }
}

// Auto cells: the predicted choice within its budget of Phong on the same backend, the
// oracle's choice timed beside it; the other cells carry no auto figures.
std::vector<std::string> autoViolations(const Json& rows) {
    std::vector<std::string> found;
    for (const Json& row : rows) {
        const bool isAuto = row.at("mode") == "auto";
        if (!isAuto) {
            for (const char* column :
                 {"budget", "auto_mix", "phong_max_error", "oracle_frame_ms_median"})
                if (!row.at(column).is_null())
                    found.push_back(fmt::format("{} on a {} cell", column, row.at("mode").dump()));
            continue;
        }
        const int budget = row.at("budget").get<int>();
        const double image = row.at("width").get<double>() * row.at("height").get<double>();
        if (row.at("phong_max_error").get<int>() > budget)
            found.push_back(fmt::format("{}: {} steps from phong, budget {}",
                                        row.at("scene").dump(),
                                        row.at("phong_max_error").get<int>(), budget));
        if (row.at("phong_coverage_mismatch_pixels").get<double>() > 1e-4 * image)
            found.push_back(fmt::format("{}: coverage differs", row.at("scene").dump()));
        if (row.at("auto_mix").get<std::string>().empty() ||
            row.at("oracle_mix").get<std::string>().empty())
            found.push_back("no mix");
        if (!(row.at("oracle_frame_ms_median").get<double>() > 0.0) ||
            !(row.at("oracle_decide_ms").get<double>() > 0.0))
            found.push_back("the oracle not timed");
        if (!(row.at("decide_ms").get<double>() >= 0.0))
            found.push_back("the prediction not timed");
    }
    return found;
}

TEST(BenchAuto, EveryAutoCellWithinItsBudgetOfPhongAndTheOracleTimedBeside) {
    std::size_t autos = 0;
    for (const Json& row : benchJson().at("rows"))
        autos += row.at("mode") == "auto";
    EXPECT_GT(autos, 0u);
    EXPECT_EQ(benchJson().at("config").at("budgets"), Json::array({2}));
    const std::vector<std::string> found = autoViolations(benchJson().at("rows"));
    EXPECT_TRUE(found.empty()) << fmt::format("{}", fmt::join(found, "; "));
    // The negative control: a doctored cell over its budget, and auto figures on a Phong cell.
    Json doctored = benchJson().at("rows");
    for (Json& row : doctored)
        if (row.at("mode") == "auto") {
            row["phong_max_error"] = row.at("budget").get<int>() + 1;
            break;
        }
    for (Json& row : doctored)
        if (row.at("mode") == "phong") {
            row["auto_mix"] = "1 phong";
            break;
        }
    EXPECT_EQ(autoViolations(doctored).size(), 2u);
}

// The lecture's ordering at equal tessellation on the shiny sphere, for highp on every
// backend.
TEST(BenchOrdering, PhongBeatsGouraudBeatsFlatAtEqualTessellation) {
    const auto violations =
        bench_checks::modeOrderingViolations(benchJson().at("rows"), "sphere", "highp");
    for (const std::string& v : violations)
        ADD_FAILURE() << v;
}

// The same ordering with several lights (several highlights) at every light count.
TEST(BenchOrdering, PhongBeatsGouraudBeatsFlatWithSeveralLights) {
    std::set<long long> counts;
    for (const Json& row : benchJson().at("rows"))
        if (row.at("scene") == "lights") counts.insert(row.at("lights").get<long long>());
    EXPECT_EQ(counts, (std::set<long long>{1, 4}));
    const auto violations =
        bench_checks::modeOrderingViolations(benchJson().at("rows"), "lights", "highp");
    for (const std::string& v : violations)
        ADD_FAILURE() << v;
}

// Each light count is measured against its own exact image: the lights scene's 1-light cells
// match the sphere at the same tessellation (same scene, same light), its 4-light cells do not.
TEST(BenchOutput, EachLightCountHasItsOwnExactImage) {
    const Image one = readImage(benchDir() / "exact" / "lights-320x240.png");
    const Image four = readImage(benchDir() / "exact" / "lights-320x240-4lights.png");
    EXPECT_TRUE(one == readImage(benchDir() / "exact" / "sphere-320x240.png"));
    EXPECT_FALSE(one == four);
    const auto rmseOf = [&](const std::string& scene, long long lights,
                            const std::string& backend) {
        for (const Json& row : benchJson().at("rows"))
            if (row.at("scene") == scene && row.at("lights") == lights &&
                row.at("tessellation") == 16 && row.at("mode") == "phong" &&
                row.at("backend") == backend && row.at("precision") == "highp")
                return row.at("rmse").get<double>();
        return -1.0;
    };
    for (const char* backend : {"egl", "cpu"}) {
        EXPECT_GE(rmseOf("lights", 1, backend), 0.0) << backend;
        EXPECT_DOUBLE_EQ(rmseOf("lights", 1, backend), rmseOf("sphere", 1, backend)) << backend;
        EXPECT_NE(rmseOf("lights", 4, backend), rmseOf("lights", 1, backend)) << backend;
    }
}

TEST(BenchOrdering, ErrorFallsAsTessellationRises) {
    for (const char* precision : {"highp", "mediump"}) {
        const auto violations =
            bench_checks::tessellationViolations(benchJson().at("rows"), "sphere", precision);
        for (const std::string& v : violations)
            ADD_FAILURE() << v;
    }
}

// Negative controls: the checks see a swapped pair and a coarse level made too good.
TEST(BenchOrdering, ChecksFailOnDoctoredResults) {
    Json swapped = benchJson().at("rows");
    for (Json& row : swapped)
        if (row.at("scene") == "sphere" && row.at("tessellation") == 16) {
            if (row.at("mode") == "phong")
                row["mode"] = "gouraud";
            else if (row.at("mode") == "gouraud")
                row["mode"] = "phong";
        }
    EXPECT_FALSE(bench_checks::modeOrderingViolations(swapped, "sphere", "highp").empty());
    Json flattened = benchJson().at("rows");
    for (Json& row : flattened)
        if (row.at("scene") == "sphere" && row.at("tessellation") == 8) row["rmse"] = 0.0;
    EXPECT_FALSE(bench_checks::tessellationViolations(flattened, "sphere", "highp").empty());
}

// The exact image the bench wrote is what renderExact gives again, with any thread count.
TEST(BenchExact, ExactImageIsDeterministic) {
    const bench::BenchConfig config = bench::quickConfig();
    const bench::BenchScene& sphere = config.scenes.front();
    const Scene framing = bench::framingScene(sphere);
    bench::BenchCell cell{sphere,
                          ShadingMode::Phong,
                          0,
                          render::BackendKind::Exact,
                          Precision::Highp,
                          Interpolation::Perspective,
                          config.sizes.front()};
    const Frame frame = bench::cellFrame(framing, cell, config);
    exact::ExactOptions one, three;
    one.samplesPerAxis = three.samplesPerAxis = config.exactSamples;
    one.threads = 1;
    three.threads = 3;
    const Image single = exact::renderExact(framing, frame, one);
    EXPECT_TRUE(single == exact::renderExact(framing, frame, three));
    EXPECT_TRUE(single == readImage(benchDir() / "exact" / "sphere-320x240.png"));
}

} // namespace
} // namespace shadelab
