#pragma once
// Runs a bench matrix (bench/bench_matrix.h): times every cell and measures its error against
// the exact image of its scene.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/accuracy.h"
#include "bench/bench_matrix.h"
#include "core/image.h"
#include "core/process_info.h"
#include "core/shards.h"
#include "core/statistics.h" // quantile, for the files that read Timing

namespace shadelab::bench {

// Frame times of one cell, in milliseconds.
struct Timing {
    std::vector<double>
        framesMs;           // every timed frame of every round (none when read back from a file)
    std::size_t frames = 0; // how many were timed: framesMs.size() when measured here
    std::vector<double> roundMediansMs; // the median of each round
    double medianMs = 0.0, q1Ms = 0.0, q3Ms = 0.0, minMs = 0.0, maxMs = 0.0;
    double readbackMedianMs = 0.0; // GPU: glReadPixels and the row flip, timed apart; cpu: 0
    double firstFrameMs = 0.0;     // a fresh renderer's first image: shader compilation, upload,
                                   // framebuffer, draw, readback (cpu: the first render)
};

// An auto cell's decision and what it is held to (docs/auto.md): the predicted choice (the
// cell's timing is its frames), the oracle's choice for the same scene, size and budget (timed
// beside it), and the predicted image against Phong on the same backend.
struct AutoFigures {
    std::string mix;       // "1 gouraud x8"
    double bound = 0.0;    // the largest predicted bound of the chosen drawings, steps
    double decideMs = 0.0; // the prediction's wall time
    int phongLargest = 0;  // largest step from Phong on the same backend, pixels both cover
    std::size_t phongCoverageMismatch = 0; // pixels covered in only one of the two
    std::string oracleMix;
    std::size_t oracleTriangles = 0;
    double oracleDecideMs = 0.0; // the oracle's wall time (its images drawn and measured)
    Timing oracleTiming;         // the oracle's choice, drawn like the cell
};

struct BenchRow {
    BenchCell cell;
    std::size_t triangles = 0;     // drawn (an auto cell: its choice's)
    std::size_t coveredPixels = 0; // alpha > 0 in the image: the fragments that land
    Timing timing;
    // The cost model's frame time for what the cell draws (choice/cost_model.h: the model auto
    // decided with on its backend); < 0 where not recorded (a bench.json of an older shadelab).
    double predictedMs = -1.0;
    Accuracy accuracy;
    std::optional<AutoFigures> autoFigures; // auto cells only
    std::size_t shard = 0;                  // which of BenchResults::shards measured it
    double trianglesPerSecond() const;
    double fragmentsPerSecond() const;
};

struct ExactImage {
    std::string scene;
    Size size;
    int lights = 1;
    exact::ExactResult result;
    double renderSeconds = 0.0;
};
// The stem of an exact image's files: "sphere-800x600", "lights-800x600-4lights" (exact/STEM.png
// in --out, STEM.exact in --exact-dir).
std::string exactImageStem(const std::string& scene, Size size, int lights);

// Who measured which groups (docs/usage.md, "The bench in shards"): a run is one shard (1/1 unless
// `bench
// --shard`), a merge (`bench --merge`) holds every shard of the matrix, each with the machine
// and build that measured its groups. Times are compared only within a shard.
struct ShardRecord {
    Shard shard;
    std::string split = "hash";       // how the groups were cut: "hash" or "durations"
    std::vector<BenchGroup> groups;   // the groups it measured, in the matrix's order
    std::vector<double> groupSeconds; // each group's wall time (its exact images not included)
    Provenance provenance;
    double totalSeconds = 0.0;
};

// Where a result came from, so that a result file can be traced to what made it: written as
// bench.json's "provenance" and as the last columns of every bench.csv row.
struct BenchResults {
    BenchConfig config;
    std::vector<BenchRow> rows;
    std::vector<ExactImage> exactImages;
    // The readback of the cells the contact sheet shows (see keepsImage()), by row index.
    std::map<std::size_t, Image> images;
    double totalSeconds = 0.0;
    Provenance provenance;           // of the run, or of the merge
    std::vector<ShardRecord> shards; // none in a bench.json from before shards

    const ExactImage* exactFor(const BenchCell& cell) const;
    // The record of the shard that measured `row` (null in files from before shards).
    const ShardRecord* measuredBy(const BenchRow& row) const;
    // Two rows' times may be compared: the same shard measured both.
    bool sameMeasurement(const BenchRow& a, const BenchRow& b) const { return a.shard == b.shard; }
    // A run of one shard of several: a part of the matrix, which the report does not read.
    bool isPartial() const { return shards.size() == 1 && shards.front().shard.count > 1; }
};

// What part of a matrix a run measures, and where it finds the exact images.
struct BenchPlan {
    Shard shard; // 1/1: every group
    // An earlier run's seconds per group (BenchGroup::text()), to cut the shards by cost
    // (`--durations`); none: by a fixed shuffle.
    std::optional<std::map<std::string, double>> groupSeconds;
    // A folder of exact images shared by the shards (`--exact-dir`): what it held when the run
    // was planned is in sharedExact (readSharedExactImages); the others are computed and
    // written to it.
    std::filesystem::path exactDir;
    std::map<std::string, exact::ExactResult> sharedExact; // by exactImageStem
};

// The indices (into `groups`) of the plan's shard, ascending. A group without a time in
// `plan.groupSeconds` counts as the median of those there.
std::vector<std::size_t> groupsOfShard(const std::vector<BenchGroup>& groups,
                                       const BenchPlan& plan);

// What the charts, the contact sheet and the report's reading look at: the first GPU backend
// (cpu if none), highp (if measured), the middle size.
render::BackendKind shownBackend(const BenchConfig& config);
Precision shownPrecision(const BenchConfig& config);
Size referenceSize(const BenchConfig& config);
bool isShown(const BenchConfig& config, const BenchCell& cell); // backend, precision and size
bool isAtReferenceSize(const BenchConfig& config, const BenchCell& cell);
// The light count the charts and readings of a scene use: its fewest (1 unless --lights).
int shownLightCount(const BenchScene& scene);
// Which cells keep their image: the shown cells of the first scene with perspective
// interpolation: the contact sheet's mode x tessellation grid.
bool keepsImage(const BenchConfig& config, const BenchCell& cell);
// Where a shard keeps such an image for the merge's contact sheet, relative to its --out:
// "renders/sphere-8-phong-egl-highp-800x600.png".
std::string keptImagePath(const BenchCell& cell);

// `progress(done, total, label)` is called before each measuring step.
using ProgressCallback = std::function<void(int done, int total, const std::string& label)>;
BenchResults runBench(const BenchConfig& config, const BenchPlan& plan = {},
                      const ProgressCallback& progress = {});

// The exact images of the plan's shard that plan.exactDir holds, read and checked before the
// run says anything, by exactImageStem (for plan.sharedExact). Throws Error for a file that is
// broken or was computed for another key.
std::map<std::string, exact::ExactResult> readSharedExactImages(const BenchConfig& config,
                                                                const BenchPlan& plan);

} // namespace shadelab::bench
