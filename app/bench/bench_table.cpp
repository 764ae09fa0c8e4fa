#include "bench/bench_table.h"

#include <fmt/format.h>

namespace shadelab::bench {
namespace {

CellValue integer(std::size_t value) { return static_cast<long long>(value); }

} // namespace

const std::vector<Column>& benchColumns() {
    static const std::vector<Column> columns = {
        {"scene", "procedural shape", [](const BenchRow& r) -> CellValue { return r.cell.scene.name; }},
        {"mode", "flat, gouraud or phong", [](const BenchRow& r) -> CellValue { return std::string(toString(r.cell.mode)); }},
        {"tessellation", "segments around (sphere, torus), quads per side (plane, teapot patch)",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.tessellation); }},
        {"triangles", "triangles drawn", [](const BenchRow& r) { return integer(r.triangles); }},
        {"backend", "egl, osmesa (llvmpipe) or cpu (the reference)",
         [](const BenchRow& r) -> CellValue { return std::string(cli::toString(r.cell.backend)); }},
        {"precision", "fragment precision: highp, or mediump (llvmpipe: real fp16; cpu: the half emulation)",
         [](const BenchRow& r) -> CellValue { return std::string(toString(r.cell.precision)); }},
        {"interpolation", "perspective (GL's) or screen (the lecture's distortion)",
         [](const BenchRow& r) -> CellValue { return std::string(toString(r.cell.interpolation)); }},
        {"lights", "point lights, each shader variant compiled for exactly that many (NUM_LIGHTS)",
         [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.lights); }},
        {"width", "image width", [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.size.width); }},
        {"height", "image height", [](const BenchRow& r) -> CellValue { return static_cast<long long>(r.cell.size.height); }},
        {"frames", "timed frames over all rounds", [](const BenchRow& r) { return integer(r.timing.framesMs.size()); }},
        {"frame_ms_median", "median warm frame time (GPU: draw + glFinish, no readback)",
         [](const BenchRow& r) -> CellValue { return r.timing.medianMs; }},
        {"frame_ms_q1", "first quartile of the frame times", [](const BenchRow& r) -> CellValue { return r.timing.q1Ms; }},
        {"frame_ms_q3", "third quartile of the frame times", [](const BenchRow& r) -> CellValue { return r.timing.q3Ms; }},
        {"frame_ms_min", "fastest frame", [](const BenchRow& r) -> CellValue { return r.timing.minMs; }},
        {"frame_ms_max", "slowest frame", [](const BenchRow& r) -> CellValue { return r.timing.maxMs; }},
        {"round_median_ms_min", "lowest of the per-round medians",
         [](const BenchRow& r) -> CellValue { return quantile(r.timing.roundMediansMs, 0.0); }},
        {"round_median_ms_max", "highest of the per-round medians",
         [](const BenchRow& r) -> CellValue { return quantile(r.timing.roundMediansMs, 1.0); }},
        {"readback_ms_median", "GPU: glReadPixels + row flip, timed apart (cpu: 0)",
         [](const BenchRow& r) -> CellValue { return r.timing.readbackMedianMs; }},
        {"first_frame_ms", "a fresh renderer's first image, shader compilation and upload included",
         [](const BenchRow& r) -> CellValue { return r.timing.firstFrameMs; }},
        {"covered_pixels", "pixels drawn (alpha > 0): the fragments that land",
         [](const BenchRow& r) { return integer(r.coveredPixels); }},
        {"triangles_per_s", "triangles / median frame time", [](const BenchRow& r) -> CellValue { return r.trianglesPerSecond(); }},
        {"fragments_per_s", "covered pixels / median frame time", [](const BenchRow& r) -> CellValue { return r.fragmentsPerSecond(); }},
        {"rmse", "RMS error against the exact image over the footprint, 8-bit steps",
         [](const BenchRow& r) -> CellValue { return r.accuracy.rmse; }},
        {"max_error", "largest channel error, 8-bit steps", [](const BenchRow& r) -> CellValue { return r.accuracy.maxError; }},
        {"p99_error", "99th percentile of the per-pixel error, 8-bit steps",
         [](const BenchRow& r) -> CellValue { return r.accuracy.p99Error; }},
        {"highlight_rmse", "RMS error where the exact specular weighting >= 0.1",
         [](const BenchRow& r) -> CellValue { return r.accuracy.highlightRmse; }},
        {"highlight_pixels", "pixels in the highlight region", [](const BenchRow& r) { return integer(r.accuracy.highlightPixels); }},
        {"interior_rmse", "RMS error on pixels the surface covers fully (no edges)",
         [](const BenchRow& r) -> CellValue { return r.accuracy.interiorRmse; }},
        {"interior_max_error", "largest channel error on those pixels",
         [](const BenchRow& r) -> CellValue { return r.accuracy.interiorMaxError; }},
        {"silhouette_mismatch_pixels", "pixels drawn but under half covered in the exact image, or the reverse",
         [](const BenchRow& r) { return integer(r.accuracy.silhouetteMismatchPixels); }},
        {"silhouette_mismatch_percent", "the same, % of the footprint",
         [](const BenchRow& r) -> CellValue { return r.accuracy.silhouetteMismatchPercent(); }},
        {"footprint_pixels", "pixels the exact image or the render covers",
         [](const BenchRow& r) { return integer(r.accuracy.footprintPixels); }},
    };
    return columns;
}

std::string csvText(const BenchResults& results) {
    std::string text;
    const auto& columns = benchColumns();
    for (std::size_t c = 0; c < columns.size(); ++c) text += fmt::format("{}{}", c ? "," : "", columns[c].name);
    text += '\n';
    for (const BenchRow& row : results.rows) {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            if (c) text += ',';
            const CellValue value = columns[c].value(row);
            if (const auto* s = std::get_if<std::string>(&value)) text += *s; // no commas in names
            else if (const auto* i = std::get_if<long long>(&value)) text += std::to_string(*i);
            else text += fmt::format("{:.6g}", std::get<double>(value));
        }
        text += '\n';
    }
    return text;
}

nlohmann::json jsonDocument(const BenchResults& results) {
    using nlohmann::json;
    const BenchConfig& config = results.config;
    json document;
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
    for (const Size& size : config.sizes) sizes.push_back(fmt::format("{}x{}", size.width, size.height));
    document["config"] = {{"quick", config.quick},        {"scenes", scenes},
                          {"sizes", sizes},               {"shininess", config.shininess},
                          {"frames", config.frames},      {"cpu_frames", config.cpuFrames},
                          {"warmup", config.warmup},      {"repeats", config.repeats},
                          {"exact_samples", config.exactSamples}};
    document["backends"] = results.backendDescriptions;
    json exact = json::array();
    for (const ExactImage& image : results.exactImages)
        exact.push_back({{"scene", image.scene},
                         {"width", image.size.width},
                         {"height", image.size.height},
                         {"lights", image.lights},
                         {"seconds", image.renderSeconds}});
    document["exact_images"] = exact;
    document["total_seconds"] = results.totalSeconds;
    json columns = json::array();
    for (const Column& column : benchColumns()) columns.push_back({{"name", column.name}, {"meaning", column.meaning}});
    document["columns"] = columns;
    json rows = json::array();
    for (const BenchRow& row : results.rows) {
        json object = json::object();
        for (const Column& column : benchColumns())
            std::visit([&](const auto& v) { object[column.name] = v; }, column.value(row));
        rows.push_back(std::move(object));
    }
    document["rows"] = std::move(rows);
    return document;
}

} // namespace shadelab::bench
