#include "bench/bench_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <type_traits>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/json_read.h"
#include "core/shards.h"
#include "core/statistics.h"
#include "core/text.h"

namespace shadelab::bench {
namespace {

using nlohmann::json;

CellValue integer(std::size_t value) { return static_cast<long long>(value); }

// `value` as T, or an Error naming `where`: a whole number within T's range (an unsigned one
// never from a negative number), a number, or a string, each checked before it is converted.
template <typename T> T valueAs(const json& value, const std::string& where) {
    if constexpr (std::is_same_v<T, bool>) {
        if (!value.is_boolean())
            throw Error("{} is {}, not true or false", where, excerpt(value.dump()));
        return value.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
        constexpr auto maximum = static_cast<std::int64_t>(
            std::min<std::uint64_t>(std::numeric_limits<T>::max(), INT64_MAX));
        constexpr auto minimum = static_cast<std::int64_t>(std::numeric_limits<T>::min());
        return static_cast<T>(jsonIntegerValue(value, where, minimum, maximum));
    } else if constexpr (std::is_floating_point_v<T>) {
        if (!value.is_number()) throw Error("{} is {}, not a number", where, excerpt(value.dump()));
        const double number = value.get<double>();
        if (!(std::abs(number) <= static_cast<double>(std::numeric_limits<T>::max())))
            throw Error("{} is {}, out of range", where, number);
        return static_cast<T>(number);
    } else {
        try {
            return value.get<T>();
        } catch (const json::exception&) {
            throw Error("{} is {}, not the expected type", where, excerpt(value.dump()));
        }
    }
}

// The row's value of the column as T, or an Error naming the row and the key.
template <typename T> T as(const json* value, const ColumnReader& reader) {
    if (!value) throw Error("{}: no \"{}\"", reader.where, reader.key);
    return valueAs<T>(*value, fmt::format("{}: \"{}\"", reader.where, reader.key));
}

// Reads a column straight into a member of the row.
#define SHADELAB_READ(member, type)                                                                \
    [](BenchRow& r, const json* v, const ColumnReader& c) { r.member = as<type>(v, c); }

// An auto cell's figure (empty for the other cells), and its reader: a member of AutoFigures,
// read where the row is an auto cell (its budget is read before).
template <typename F> CellValue autoValue(const BenchRow& r, F get) {
    if (!r.autoFigures) return std::monostate{};
    return get(*r.autoFigures);
}
#define SHADELAB_AUTO(member, cast)                                                                \
    [](const BenchRow& r) {                                                                        \
        return autoValue(r, [](const AutoFigures& a) -> CellValue { return cast(a.member); });     \
    },                                                                                             \
        [](BenchRow& r, const json* v, const ColumnReader& c) {                                    \
            if (!r.cell.isAuto()) return;                                                          \
            if (!r.autoFigures) r.autoFigures.emplace();                                           \
            r.autoFigures->member = as<decltype(AutoFigures{}.member)>(v, c);                      \
        }
std::string asText(const std::string& s) { return s; }
long long asInteger(std::size_t n) { return static_cast<long long>(n); }
long long asInt(int n) { return n; }
double asReal(double x) { return x; }

// What a cell is: its scene and backend.
std::vector<Column> cellColumns() {
    return {
        {"scene", "procedural shape",
         [](const BenchRow& r) -> CellValue { return r.cell.scene.name; },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             const std::string name = as<std::string>(v, c);
             const auto scene = std::find_if(c.config.scenes.begin(), c.config.scenes.end(),
                                             [&](const BenchScene& s) { return s.name == name; });
             if (scene == c.config.scenes.end())
                 throw Error("{}: scene '{}' is not in config.scenes", c.where, name);
             r.cell.scene = *scene;
         }},
        {"mode", "flat, gouraud, phong, or auto (--mode auto's choice, the budget column's E)",
         [](const BenchRow& r) -> CellValue { return r.cell.modeName(); },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             const std::string mode = as<std::string>(v, c);
             r.cell.mode = mode == "auto" ? ShadingMode::Phong : parseMode(mode, c.where);
             r.cell.budget = mode == "auto" ? -1 : 0; // the budget column says which
         }},
        {"tessellation", "segments around (sphere, torus), quads per side (plane, teapot patch)",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.tessellation); },
         SHADELAB_READ(cell.tessellation, int)},
        {"triangles", "triangles drawn", [](const BenchRow& r) { return integer(r.triangles); },
         SHADELAB_READ(triangles, std::size_t)},
        {"backend", "egl, osmesa (llvmpipe) or cpu (the reference)",
         [](const BenchRow& r) -> CellValue {
             return std::string(render::toString(r.cell.backend));
         },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.cell.backend = parseBackend(as<std::string>(v, c), c.where);
         }},
    };
}

// How the cell draws: precision, interpolation, lights, budget and size.
std::vector<Column> drawingColumns() {
    return {
        {"precision",
         "fragment precision: highp, or mediump (llvmpipe: real fp16; cpu: the half emulation)",
         [](const BenchRow& r) -> CellValue { return std::string(toString(r.cell.precision)); },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.cell.precision = parsePrecision(as<std::string>(v, c), c.where);
         }},
        {"interpolation", "perspective (GL's) or screen (the lecture's distortion)",
         [](const BenchRow& r) -> CellValue { return std::string(toString(r.cell.interpolation)); },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.cell.interpolation = parseInterpolation(as<std::string>(v, c), c.where);
         }},
        {"lights", "point lights, each shader variant compiled for exactly that many (NUM_LIGHTS)",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.lights); },
         // Files written before the lights study have no "lights": one light.
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.cell.lights = v ? as<int>(v, c) : 1;
         }},
        {"budget",
         "auto: the error budget E, 8-bit steps from Phong on the same backend (empty: not auto)",
         [](const BenchRow& r) -> CellValue {
             return r.cell.isAuto() ? CellValue(static_cast<long long>(r.cell.budget))
                                    : CellValue(std::monostate{});
         },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             if (r.cell.budget == 0) return; // not auto
             r.cell.budget = as<int>(v, c);
             if (r.cell.budget < 1 || r.cell.budget > 255)
                 throw Error("{}: \"budget\" {} is not 1 to 255", c.where, r.cell.budget);
             r.autoFigures.emplace();
         }},
        {"width", "image width",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.size.width); },
         SHADELAB_READ(cell.size.width, int)},
        {"height", "image height",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.size.height); },
         SHADELAB_READ(cell.size.height, int)},
    };
}

// How long its frames took: their count and quartiles, and the prediction.
std::vector<Column> frameColumns() {
    return {
        {"frames", "timed frames over all rounds",
         [](const BenchRow& r) { return integer(r.timing.frames); },
         // The single frames are not in the file, only how many there were.
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             const std::size_t most =
                 static_cast<std::size_t>(std::max(c.config.frames, c.config.cpuFrames)) *
                 static_cast<std::size_t>(c.config.repeats);
             r.timing.frames = as<std::size_t>(v, c);
             if (r.timing.frames > most)
                 throw Error(
                     "{}: \"frames\" {} is more than the config's frames times its repeats ({})",
                     c.where, r.timing.frames, most);
         }},
        {"frame_ms_median", "median warm frame time (GPU: draw + glFinish, no readback)",
         [](const BenchRow& r) -> CellValue { return r.timing.medianMs; },
         SHADELAB_READ(timing.medianMs, double)},
        {"frame_ms_q1", "first quartile of the frame times",
         [](const BenchRow& r) -> CellValue { return r.timing.q1Ms; },
         SHADELAB_READ(timing.q1Ms, double)},
        {"frame_ms_q3", "third quartile of the frame times",
         [](const BenchRow& r) -> CellValue { return r.timing.q3Ms; },
         SHADELAB_READ(timing.q3Ms, double)},
        {"frame_ms_min", "fastest frame",
         [](const BenchRow& r) -> CellValue { return r.timing.minMs; },
         SHADELAB_READ(timing.minMs, double)},
        {"frame_ms_max", "slowest frame",
         [](const BenchRow& r) -> CellValue { return r.timing.maxMs; },
         SHADELAB_READ(timing.maxMs, double)},
        {"predicted_ms",
         "the cost model's frame time for what the cell draws (docs/auto.md: the model auto "
         "decides with)",
         [](const BenchRow& r) -> CellValue {
             return r.predictedMs >= 0.0 ? CellValue(r.predictedMs) : CellValue(std::monostate{});
         },
         // Files of a shadelab before the cost model's terms have none: not recorded.
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.predictedMs = v && !v->is_null() ? as<double>(v, c) : -1.0;
             if (v && !v->is_null() && !(r.predictedMs >= 0.0 && r.predictedMs < 1e9))
                 throw Error("{}: \"predicted_ms\" {} is not a time", c.where, r.predictedMs);
         }},
    };
}

// Its rounds, its read-back and first frame, and the rates they give.
std::vector<Column> rateColumns() {
    return {
        {"round_median_ms_min", "lowest of the per-round medians",
         [](const BenchRow& r) -> CellValue {
             return shadelab::quantile(r.timing.roundMediansMs, 0.0);
         },
         // The file keeps the lowest and the highest round median: read back as two rounds.
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.timing.roundMediansMs.resize(2);
             r.timing.roundMediansMs[0] = as<double>(v, c);
         }},
        {"round_median_ms_max", "highest of the per-round medians",
         [](const BenchRow& r) -> CellValue {
             return shadelab::quantile(r.timing.roundMediansMs, 1.0);
         },
         [](BenchRow& r, const json* v, const ColumnReader& c) {
             r.timing.roundMediansMs.resize(2);
             r.timing.roundMediansMs[1] = as<double>(v, c);
         }},
        {"readback_ms_median", "GPU: glReadPixels + row flip, timed apart (cpu: 0)",
         [](const BenchRow& r) -> CellValue { return r.timing.readbackMedianMs; },
         SHADELAB_READ(timing.readbackMedianMs, double)},
        {"first_frame_ms", "a fresh renderer's first image, shader compilation and upload included",
         [](const BenchRow& r) -> CellValue { return r.timing.firstFrameMs; },
         SHADELAB_READ(timing.firstFrameMs, double)},
        {"covered_pixels", "pixels drawn (alpha > 0): the fragments that land",
         [](const BenchRow& r) { return integer(r.coveredPixels); },
         SHADELAB_READ(coveredPixels, std::size_t)},
        {"triangles_per_s", "triangles / median frame time",
         [](const BenchRow& r) -> CellValue { return r.trianglesPerSecond(); }, nullptr},
        {"fragments_per_s", "covered pixels / median frame time",
         [](const BenchRow& r) -> CellValue { return r.fragmentsPerSecond(); }, nullptr},
    };
}

// How far from the exact image: the errors, where they fall, the footprint.
std::vector<Column> accuracyColumns() {
    return {
        {"rmse", "RMS error against the exact image over the footprint, 8-bit steps",
         [](const BenchRow& r) -> CellValue { return r.accuracy.rmse; },
         SHADELAB_READ(accuracy.rmse, double)},
        {"max_error", "largest channel error, 8-bit steps",
         [](const BenchRow& r) -> CellValue { return r.accuracy.maxError; },
         SHADELAB_READ(accuracy.maxError, double)},
        {"p99_error", "99th percentile of the per-pixel error, 8-bit steps",
         [](const BenchRow& r) -> CellValue { return r.accuracy.p99Error; },
         SHADELAB_READ(accuracy.p99Error, double)},
        {"highlight_rmse", "RMS error where the exact specular weighting >= 0.1",
         [](const BenchRow& r) -> CellValue { return r.accuracy.highlightRmse; },
         SHADELAB_READ(accuracy.highlightRmse, double)},
        {"highlight_pixels", "pixels in the highlight region",
         [](const BenchRow& r) { return integer(r.accuracy.highlightPixels); },
         SHADELAB_READ(accuracy.highlightPixels, std::size_t)},
        {"interior_rmse", "RMS error on pixels the surface covers fully (no edges)",
         [](const BenchRow& r) -> CellValue { return r.accuracy.interiorRmse; },
         SHADELAB_READ(accuracy.interiorRmse, double)},
        {"interior_max_error", "largest channel error on those pixels",
         [](const BenchRow& r) -> CellValue { return r.accuracy.interiorMaxError; },
         SHADELAB_READ(accuracy.interiorMaxError, double)},
        {"silhouette_mismatch_pixels",
         "pixels drawn but under half covered in the exact image, or the reverse",
         [](const BenchRow& r) { return integer(r.accuracy.silhouetteMismatchPixels); },
         SHADELAB_READ(accuracy.silhouetteMismatchPixels, std::size_t)},
        {"silhouette_mismatch_percent", "the same, % of the footprint",
         [](const BenchRow& r) -> CellValue { return r.accuracy.silhouetteMismatchPercent(); },
         nullptr},
        {"footprint_pixels", "pixels the exact image or the render covers",
         [](const BenchRow& r) { return integer(r.accuracy.footprintPixels); },
         SHADELAB_READ(accuracy.footprintPixels, std::size_t)},
        // Auto cells (docs/auto.md): the prediction, and the oracle's choice timed beside it.
    };
}

// --mode auto's cells: the decision, its bound and its cost, and the oracle's.
std::vector<Column> autoColumns() {
    return {
        {"auto_mix", "auto: the predicted choice (\"1 gouraud x8\"), what the cell draws",
         SHADELAB_AUTO(mix, asText)},
        {"auto_bound", "auto: the largest a priori bound of the chosen drawings, steps",
         SHADELAB_AUTO(bound, asReal)},
        {"decide_ms", "auto: the prediction's wall time", SHADELAB_AUTO(decideMs, asReal)},
        {"phong_max_error",
         "auto: largest step from Phong on the same backend, pixels both cover (<= budget)",
         SHADELAB_AUTO(phongLargest, asInt)},
        {"phong_coverage_mismatch_pixels", "auto: pixels covered in only one of the cell and Phong",
         SHADELAB_AUTO(phongCoverageMismatch, asInteger)},
        {"oracle_mix",
         "auto: the oracle's choice (drawn and measured) for the same scene, size and budget",
         SHADELAB_AUTO(oracleMix, asText)},
        {"oracle_triangles", "auto: triangles the oracle's choice draws",
         SHADELAB_AUTO(oracleTriangles, asInteger)},
        {"oracle_decide_ms", "auto: the oracle's wall time (its images drawn and measured)",
         SHADELAB_AUTO(oracleDecideMs, asReal)},
        {"oracle_frame_ms_median",
         "auto: median frame time of the oracle's choice, timed with the cell",
         SHADELAB_AUTO(oracleTiming.medianMs, asReal)},
        {"oracle_frame_ms_q1", "auto: its first quartile",
         SHADELAB_AUTO(oracleTiming.q1Ms, asReal)},
        {"oracle_frame_ms_q3", "auto: its third quartile",
         SHADELAB_AUTO(oracleTiming.q3Ms, asReal)},
    };
}

} // namespace

const std::vector<Column>& benchColumns() {
    static const std::vector<Column> columns = [] {
        std::vector<Column> all;
        for (std::vector<Column> group : {cellColumns(), drawingColumns(), frameColumns(),
                                          rateColumns(), accuracyColumns(), autoColumns()})
            all.insert(all.end(), std::make_move_iterator(group.begin()),
                       std::make_move_iterator(group.end()));
        return all;
    }();
    return columns;
}
#undef SHADELAB_READ
#undef SHADELAB_AUTO

namespace {

// The provenance columns, last in every row: the same in each row but the driver, so that rows
// of different runs pasted into one file still say where each came from.
constexpr const char* kProvenanceColumns[] = {"shadelab_version", "commit",  "date",
                                              "command_line",     "machine", "driver"};

} // namespace

std::string csvText(const BenchResults& results) {
    std::string text;
    const auto& columns = benchColumns();
    for (std::size_t c = 0; c < columns.size(); ++c)
        text += fmt::format("{}{}", c ? "," : "", columns[c].name);
    for (const char* name : kProvenanceColumns)
        text += fmt::format(",{}", name);
    text += '\n';
    for (const BenchRow& row : results.rows) {
        // Each row names what measured it: in a merge, its shard's machine and build.
        const ShardRecord* shard = results.measuredBy(row);
        const Provenance& p = shard ? shard->provenance : results.provenance;
        for (std::size_t c = 0; c < columns.size(); ++c) {
            if (c) text += ',';
            const CellValue value = columns[c].value(row);
            if (std::holds_alternative<std::monostate>(value)) continue; // empty
            if (const auto* s = std::get_if<std::string>(&value))
                text += csvField(*s);
            else if (const auto* i = std::get_if<long long>(&value))
                text += std::to_string(*i);
            else
                text += fmt::format("{:.6g}", std::get<double>(value));
        }
        const auto driver = p.drivers.find(render::toString(row.cell.backend));
        for (const std::string& field :
             {p.version, p.commit, p.date, p.commandLine, p.machine,
              driver == p.drivers.end() ? std::string() : driver->second})
            text += ',' + csvField(field);
        text += '\n';
    }
    return text;
}

namespace {

using nlohmann::json;

// The matrix: what a file read back measures again (resultsFromJson's readConfig).
json configJson(const BenchConfig& config) {
    json scenes = json::array();
    for (const BenchScene& scene : config.scenes) {
        json sceneSizes = json::array();
        for (const Size& size : sizesOf(scene, config))
            sceneSizes.push_back(fmt::format("{}x{}", size.width, size.height));
        scenes.push_back({{"name", scene.name},
                          {"tessellations", scene.tessellations},
                          {"sizes", sceneSizes},
                          {"light_counts", scene.lightCounts}});
    }
    json sizes = json::array();
    for (const Size& size : config.sizes)
        sizes.push_back(fmt::format("{}x{}", size.width, size.height));
    json modes = json::array(), backends = json::array(), precisions = json::array();
    for (ShadingMode mode : config.modes)
        modes.push_back(toString(mode));
    for (render::BackendKind backend : config.backends)
        backends.push_back(render::toString(backend));
    for (Precision precision : config.precisions)
        precisions.push_back(toString(precision));
    return {{"quick", config.quick},
            {"scenes", scenes},
            {"budgets", config.budgets},
            {"modes", modes},
            {"backends", backends},
            {"precisions", precisions},
            {"sizes", sizes},
            {"shininess", config.shininess},
            {"frames", config.frames},
            {"cpu_frames", config.cpuFrames},
            {"warmup", config.warmup},
            {"repeats", config.repeats},
            {"exact_samples", config.exactSamples},
            {"switch_warmup_ms", config.switchWarmupMs}};
}

json shardsJson(const std::vector<ShardRecord>& records) {
    json shards = json::array();
    for (const ShardRecord& record : records) {
        json groups = json::array();
        for (std::size_t g = 0; g < record.groups.size(); ++g)
            groups.push_back(
                {{"group", record.groups[g].text()},
                 {"seconds", g < record.groupSeconds.size() && std::isfinite(record.groupSeconds[g])
                                 ? json(record.groupSeconds[g])
                                 : json(nullptr)}});
        shards.push_back({{"shard", record.shard.text()},
                          {"split", record.split},
                          {"groups", groups},
                          {"provenance", provenanceJson(record.provenance)},
                          {"total_seconds", record.totalSeconds}});
    }
    return shards;
}

json exactImagesJson(const std::vector<ExactImage>& images) {
    json exact = json::array();
    for (const ExactImage& image : images)
        exact.push_back({{"scene", image.scene},
                         {"width", image.size.width},
                         {"height", image.size.height},
                         {"lights", image.lights},
                         {"seconds", image.renderSeconds}});
    return exact;
}

json columnsJson() {
    json columns = json::array();
    for (const Column& column : benchColumns())
        columns.push_back({{"name", column.name}, {"meaning", column.meaning}});
    return columns;
}

// Each row a column name to its value (null where the column has none).
json rowsJson(const std::vector<BenchRow>& benchRows) {
    json rows = json::array();
    for (const BenchRow& row : benchRows) {
        json object = json::object();
        for (const Column& column : benchColumns())
            std::visit(
                [&](const auto& v) {
                    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>)
                        object[column.name] = nullptr;
                    else
                        object[column.name] = v;
                },
                column.value(row));
        rows.push_back(std::move(object));
    }
    return rows;
}

} // namespace

nlohmann::json jsonDocument(const BenchResults& results) {
    json document;
    document["config"] = configJson(results.config);
    document["provenance"] = provenanceJson(results.provenance);
    document["shards"] = shardsJson(results.shards);
    document["exact_images"] = exactImagesJson(results.exactImages);
    document["total_seconds"] = results.totalSeconds;
    document["columns"] = columnsJson();
    document["rows"] = rowsJson(results.rows);
    return document;
}

} // namespace shadelab::bench

namespace shadelab::bench {
namespace {

using nlohmann::json;

// `object[key]` with the path in the message when it is missing or of the wrong type.
template <typename T> T field(const json& object, const char* key, const std::string& where) {
    if (!object.is_object()) throw Error("{}: is {}, not an object", where, excerpt(object.dump()));
    const auto it = object.find(key);
    if (it == object.end()) throw Error("{}: no \"{}\"", where, key);
    return valueAs<T>(*it, fmt::format("{}: \"{}\"", where, key));
}

// A whole number of the config within the limits the command line sets.
int configInteger(const json& config, const char* key, int minimum, int maximum) {
    return static_cast<int>(jsonInteger(config, key, "config", minimum, maximum));
}

// A list of the config, each element read by `read` and none twice (a file is a stranger's:
// a list that names a value twice would measure it twice, and the report reads it once).
template <typename T, typename Read>
std::vector<T> uniqueList(const json& object, const char* key, const std::string& where,
                          std::size_t maxElements, Read read) {
    const json& list = jsonArray(object, key, where, maxElements);
    std::vector<T> values;
    for (std::size_t i = 0; i < list.size(); ++i) {
        T value = read(list[i], fmt::format("{}.{}[{}]", where, key, i));
        if (std::find(values.begin(), values.end(), value) != values.end())
            throw Error("{}.{}[{}]: {} is there twice", where, key, i, excerpt(list[i].dump()));
        values.push_back(std::move(value));
    }
    return values;
}

template <typename T> void appendOnce(std::vector<T>& values, T value) {
    if (std::find(values.begin(), values.end(), value) == values.end()) values.push_back(value);
}

// "sphere:64" of a matrix's groups (by name: a file's list may be long); throws naming `where`
// otherwise.
BenchGroup groupNamed(const std::map<std::string, BenchGroup>& groups, const std::string& text,
                      const std::string& where) {
    const auto it = groups.find(text);
    if (it == groups.end())
        throw Error("{}: \"{}\" is not a group of the file's matrix", where, text);
    return it->second;
}

// The shard records, and which of them measured each row: the one whose groups hold the row's.
void readShards(const json& list, BenchResults& results) {
    std::map<std::string, BenchGroup> groups;
    for (const BenchGroup& group : benchGroups(results.config))
        groups.emplace(group.text(), group);
    std::map<std::string, std::size_t> owner; // group -> record
    for (const json& entry : list) {
        const std::string where = fmt::format("shards[{}]", results.shards.size());
        ShardRecord record;
        record.shard = parseShard(field<std::string>(entry, "shard", where), where + ".shard");
        record.split = jsonString(entry, "split", where, 64);
        if (record.split != "hash" && record.split != "durations")
            throw Error("{}: \"split\" '{}' is not hash or durations", where,
                        excerpt(record.split));
        for (const json& g : jsonArray(entry, "groups", where, groups.size())) {
            const std::string at = fmt::format("{}.groups[{}]", where, record.groups.size());
            record.groups.push_back(groupNamed(groups, field<std::string>(g, "group", at), at));
            const auto seconds = g.find("seconds");
            record.groupSeconds.push_back(seconds == g.end() || seconds->is_null()
                                              ? std::nan("")
                                              : jsonNumber(g, "seconds", at, 0.0, 1e12));
            if (!owner.emplace(record.groups.back().text(), results.shards.size()).second)
                throw Error("{}: group {} is in two shards", at, record.groups.back().text());
        }
        record.provenance =
            provenanceFromJson(jsonObject(entry, "provenance", where), where + ".provenance");
        record.totalSeconds = jsonNumber(entry, "total_seconds", where, 0.0, 1e12);
        results.shards.push_back(std::move(record));
    }
    for (std::size_t i = 0; i < results.rows.size(); ++i) {
        BenchRow& row = results.rows[i];
        const auto it = owner.find(groupOf(row.cell).text());
        if (it == owner.end())
            throw Error("rows[{}]: {} is of group {}, which no shard measured", i, row.cell.label(),
                        groupOf(row.cell).text());
        row.shard = it->second;
    }
}

bool sameSize(Size a, Size b) { return a.width == b.width && a.height == b.height; }

Size sizeAt(const json& value, const std::string& where) {
    return parseSize(jsonStringValue(value, where, 64), where);
}

// `object`'s "sizes", none twice.
std::vector<Size> uniqueSizes(const json& object, const std::string& where) {
    const json& list = jsonArray(object, "sizes", where, 64);
    std::vector<Size> sizes;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Size size = sizeAt(list[i], fmt::format("{}.sizes[{}]", where, i));
        if (std::any_of(sizes.begin(), sizes.end(),
                        [&](Size other) { return sameSize(size, other); }))
            throw Error("{}.sizes[{}]: {}x{} is there twice", where, i, size.width, size.height);
        sizes.push_back(size);
    }
    return sizes;
}

void readConfigNumbers(const json& config_, BenchConfig& config) {
    // The limits of the command line (cli/bench_command.cpp): a file may not ask for more.
    config.quick = field<bool>(config_, "quick", "config");
    config.shininess = static_cast<float>(jsonNumber(config_, "shininess", "config", 0.0, 1e6));
    config.frames = configInteger(config_, "frames", 1, 100000);
    config.cpuFrames = configInteger(config_, "cpu_frames", 1, 100000);
    config.warmup = configInteger(config_, "warmup", 0, 100000);
    config.repeats = configInteger(config_, "repeats", 1, 1000);
    config.exactSamples = configInteger(config_, "exact_samples", 1, 64);
    // Files written before the switch warm-up existed had none.
    config.switchWarmupMs = config_.contains("switch_warmup_ms")
                                ? jsonNumber(config_, "switch_warmup_ms", "config", 0.0, 1e6)
                                : 0.0;
}

// One of config.scenes, not yet among `config`'s.
BenchScene readScene(const json& entry, const std::string& where, const BenchConfig& config) {
    BenchScene scene = benchScene(jsonString(entry, "name", where, 64));
    if (std::any_of(config.scenes.begin(), config.scenes.end(),
                    [&](const BenchScene& s) { return s.name == scene.name; }))
        throw Error("{}: the {} is there twice", where, scene.name);
    // checkMatrixSize's limits, said before anything is read of the lists.
    if (const json& ladder = jsonArray(entry, "tessellations", where, 1u << 20);
        ladder.size() > 256)
        throw Error("{}: the {} has {} tessellations, more than the 256 a matrix may have", where,
                    scene.name, ladder.size());
    if (const json& sizes = jsonArray(entry, "sizes", where, 1u << 20); sizes.size() > 64)
        throw Error("{}: the {} has {} sizes, more than the 64 a matrix may have", where,
                    scene.name, sizes.size());
    scene.tessellations = uniqueList<int>(
        entry, "tessellations", where, 256, [](const json& v, const std::string& at) {
            return static_cast<int>(jsonIntegerValue(v, at, 1, 4096));
        });
    scene.sizes = uniqueSizes(entry, where);
    if (scene.sizes.size() == config.sizes.size() &&
        std::equal(scene.sizes.begin(), scene.sizes.end(), config.sizes.begin(), sameSize))
        scene.sizes.clear(); // the config's: as fullConfig() and quickConfig() leave them
    // Files written before the lights study have no "light_counts": one light.
    scene.lightCounts =
        entry.contains("light_counts")
            ? uniqueList<int>(entry, "light_counts", where, 16,
                              [](const json& v, const std::string& at) {
                                  return static_cast<int>(jsonIntegerValue(v, at, 1, 16));
                              })
            : std::vector<int>{1};
    std::sort(scene.lightCounts.begin(),
              scene.lightCounts.end()); // BenchScene keeps them ascending
    return scene;
}

// The matrix of the file; `listed`: the file lists the modes, backends and precisions (older
// files leave them to the rows).
BenchConfig readConfig(const json& config_, bool listed) {
    BenchConfig config;
    readConfigNumbers(config_, config);
    config.sizes = uniqueSizes(config_, "config");
    const json& scenes = jsonArray(config_, "scenes", "config", 64);
    for (const json& entry : scenes)
        config.scenes.push_back(
            readScene(entry, fmt::format("config.scenes[{}]", config.scenes.size()), config));
    // Files written before auto cells have no "budgets".
    if (config_.contains("budgets"))
        config.budgets = uniqueList<int>(
            config_, "budgets", "config", 255, [](const json& v, const std::string& at) {
                return static_cast<int>(jsonIntegerValue(v, at, 1, 255));
            });
    if (listed) {
        config.modes = uniqueList<ShadingMode>(config_, "modes", "config", 8,
                                               [](const json& v, const std::string& at) {
                                                   return parseMode(jsonStringValue(v, at, 64), at);
                                               });
        config.backends = uniqueList<render::BackendKind>(
            config_, "backends", "config", 8, [](const json& v, const std::string& at) {
                return parseBackend(jsonStringValue(v, at, 64), at);
            });
        config.precisions = uniqueList<Precision>(
            config_, "precisions", "config", 8, [](const json& v, const std::string& at) {
                return parsePrecision(jsonStringValue(v, at, 64), at);
            });
    }
    // What is expanded from the file's matrix (its groups, the merge's cells) stays within what a
    // bench measures; checked before the rows, which are held to its cells.
    checkMatrixSize(config, "config");
    return config;
}

// The rows, each a cell of the matrix once.
void readRows(const json& document, bool listed, BenchResults& results) {
    BenchConfig& config = results.config;
    std::set<std::string> cells; // the matrix's, when the file lists its dimensions
    if (listed)
        for (const BenchCell& cell : expandMatrix(config))
            cells.insert(cell.label());
    std::set<std::string> seen;
    for (const json& row : jsonArray(document, "rows", "top level", 100'000)) {
        const std::string where = fmt::format("rows[{}]", results.rows.size());
        if (!row.is_object()) throw Error("{}: not an object", where);
        BenchRow r;
        // Every column the table writes is read back by the same table.
        for (const Column& column : benchColumns()) {
            if (!column.read) continue;
            const auto it = row.find(column.name);
            column.read(r, it == row.end() ? nullptr : &*it,
                        ColumnReader{where, column.name, config});
        }
        const std::string label = r.cell.label();
        if (listed && !cells.contains(label))
            throw Error("{}: {} is not a cell of the file's matrix", where, label);
        if (!seen.insert(label).second) throw Error("{}: {} is there twice", where, label);
        if (!listed) { // older files: the lists in the order the rows first use them
            appendOnce(config.modes, r.cell.mode);
            appendOnce(config.backends, r.cell.backend);
            appendOnce(config.precisions, r.cell.precision);
        }
        results.rows.push_back(std::move(r));
    }
}

void readExactImages(const json& document, BenchResults& results) {
    const BenchConfig& config = results.config;
    // The exact images: each of a scene, a size and a light count of the matrix, once.
    std::set<std::string> exactStems;
    for (const json& entry : jsonArray(document, "exact_images", "top level", 100'000)) {
        const std::string where = fmt::format("exact_images[{}]", results.exactImages.size());
        ExactImage image;
        image.scene = jsonString(entry, "scene", where, 64);
        const auto scene = std::find_if(config.scenes.begin(), config.scenes.end(),
                                        [&](const BenchScene& s) { return s.name == image.scene; });
        if (scene == config.scenes.end())
            throw Error("{}: scene '{}' is not in config.scenes", where, excerpt(image.scene));
        image.size = {static_cast<int>(jsonInteger(entry, "width", where, 1, 8192)),
                      static_cast<int>(jsonInteger(entry, "height", where, 1, 8192))};
        const std::vector<Size>& sizes = sizesOf(*scene, config);
        if (std::none_of(sizes.begin(), sizes.end(),
                         [&](Size s) { return sameSize(s, image.size); }))
            throw Error("{}: {}x{} is not a size of the {}", where, image.size.width,
                        image.size.height, image.scene);
        image.lights = entry.contains("lights")
                           ? static_cast<int>(jsonInteger(entry, "lights", where, 1, 16))
                           : 1;
        if (std::find(scene->lightCounts.begin(), scene->lightCounts.end(), image.lights) ==
            scene->lightCounts.end())
            throw Error("{}: {} lights is not a light count of the {}", where, image.lights,
                        image.scene);
        if (!exactStems.insert(exactImageStem(image.scene, image.size, image.lights)).second)
            throw Error("{}: the {} at {}x{} is there twice", where, image.scene, image.size.width,
                        image.size.height);
        image.renderSeconds = jsonNumber(entry, "seconds", where, 0.0, 1e9);
        results.exactImages.push_back(std::move(image));
    }
}

void readProvenance(const json& document, BenchResults& results) {
    if (document.contains("provenance")) {
        results.provenance =
            provenanceFromJson(jsonObject(document, "provenance", "top level"), "provenance");
    } else { // a bench.json from before provenance: the drivers and the machine only
        results.provenance.drivers =
            field<std::map<std::string, std::string>>(document, "backends", "top level");
        if (document.contains("machine"))
            results.provenance.machine = field<std::string>(document, "machine", "top level");
    }
}

} // namespace

BenchResults resultsFromJson(const json& document) {
    if (!document.is_object()) throw Error("the document is not an object");
    BenchResults results;
    const json& config_ = jsonObject(document, "config", "top level");
    const bool listed = config_.contains("modes");
    results.config = readConfig(config_, listed);
    readRows(document, listed, results);
    readExactImages(document, results);
    results.totalSeconds = jsonNumber(document, "total_seconds", "top level", 0.0, 1e12);
    readProvenance(document, results);
    // Files written before shards have none: their rows are one run's.
    if (document.contains("shards"))
        readShards(jsonArray(document, "shards", "top level", 100'000), results);
    return results;
}

} // namespace shadelab::bench

namespace shadelab::bench {

BenchResults readBenchJson(const std::filesystem::path& path, const std::string& what) {
    const std::vector<std::uint8_t> text = readRegularFile(path, std::uintmax_t{1} << 30, what);
    return resultsFromText(
        std::string_view(reinterpret_cast<const char*>(text.data()), text.size()), what);
}

BenchResults resultsFromText(std::string_view text, const std::string& what) {
    // bench.json nests 5 levels (config.scenes[i].sizes): anything much deeper is no bench's.
    const nlohmann::json document = parseStrangerJson(text, 32, what + ": not a bench.json");
    try {
        return resultsFromJson(document);
    } catch (const nlohmann::json::exception& e) {
        throw Error("{}: not a bench.json: {}", what, excerpt(e.what(), 160));
    } catch (const Error& e) {
        throw Error("{}: not a bench.json: {}", what, e.what());
    }
}

} // namespace shadelab::bench
