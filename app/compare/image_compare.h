#pragma once
// Comparing two images the way OpenImageIO's idiff does (its thresholds, its pass / warn /
// fail verdict, its error statistics from ImageBufAlgo::compare), plus what a renderer
// comparison needs on top: errors in 8-bit steps, and coverage (pixels drawn in one image and
// background in the other).
#include <limits>
#include <optional>
#include <string>

#include "core/image.h"

namespace shadelab {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// idiff's conventions: thresholds are channel differences as a fraction of full scale (1.0 =
// 255 steps). A pixel "fails" when any channel differs by more than `fail`; the comparison
// fails when more than `failPercent` % of pixels fail, or any differs by more than `hardFail`.
// Likewise for warnings.
struct CompareThresholds {
    double fail = 1e-6;
    double failPercent = 0.0;
    double hardFail = kInfinity;
    double warn = 1e-6;
    double warnPercent = 0.0;
    double hardWarn = kInfinity;
};

// The agreement shadelab expects between llvmpipe and its reference (docs/agreement.md): at
// most 0.05% of pixels more than one 8-bit step apart; a warning past 1% over half a step.
// `compare`'s defaults and a suite's.
inline CompareThresholds rendererAgreementThresholds() {
    CompareThresholds t;
    t.fail = 1.5 / 255.0;
    t.failPercent = 0.05;
    t.warn = 0.5 / 255.0;
    t.warnPercent = 1.0;
    return t;
}

enum class CompareVerdict { Pass, Warn, Fail };
const char* toString(CompareVerdict verdict);

struct CompareResult {
    int width = 0, height = 0;
    // From ImageBufAlgo::compare, in 8-bit steps (255 = full scale).
    double maxError = 0.0;  // the largest channel difference
    int maxX = 0, maxY = 0; // where it is (row 0 at the top)
    double meanError = 0.0; // mean absolute channel difference
    double rmse = 0.0;
    double psnr = kInfinity; // dB; infinite for identical images
    std::size_t failingPixels = 0, warningPixels = 0;
    // Coverage, when a background colour is known: drawn in A only, drawn in B only.
    std::optional<std::size_t> coveredOnlyInA, coveredOnlyInB;
    CompareVerdict verdict = CompareVerdict::Pass;

    std::size_t pixelCount() const { return static_cast<std::size_t>(width) * height; }
    double failingPercent() const;
    std::string summary() const; // the human-readable lines `diff` and `compare` print
    std::string json() const;
};

// Throws Error if the sizes differ. `background`: the colour of "nothing drawn" in both.
CompareResult compareImages(const Image& a, const Image& b, const CompareThresholds& thresholds,
                            std::optional<Rgba8> background = std::nullopt);

// The largest of the four channel differences of two pixels, in 8-bit steps.
int channelDifference(Rgba8 a, Rgba8 b);

// A difference picture for people: image A dimmed to grey where the images agree, and the
// largest channel difference of each pixel in colour: 1 step blue, 2-3 green, 4-15 yellow,
// 16 or more red; magenta where only one image has something drawn.
Image differenceHeatmap(const Image& a, const Image& b,
                        std::optional<Rgba8> background = std::nullopt);

// The heat map's scale, as its legends draw it: each band of differences (in 8-bit steps, `to`
// included; the last open-ended) and its colour, then the colour of "drawn in one image only".
struct HeatmapBand {
    int from, to;
    Rgba8 color;
    const char* label; // "1", "2-3", "4-15", "16+"
};
inline constexpr HeatmapBand kHeatmapBands[] = {{1, 1, {40, 90, 255, 255}, "1"},
                                                {2, 3, {0, 220, 60, 255}, "2-3"},
                                                {4, 15, {255, 230, 0, 255}, "4-15"},
                                                {16, 255, {255, 30, 0, 255}, "16+"}};
inline constexpr Rgba8 kHeatmapCoverageColor{255, 0, 255, 255};

// Parses a threshold as idiff writes it (0.004) or in 8-bit steps (1/255). Throws Error naming
// the option.
double parseThreshold(const std::string& option, const std::string& text);

} // namespace shadelab
