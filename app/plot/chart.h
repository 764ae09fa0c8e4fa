#pragma once
// A scatter / line chart drawn into an Image: the bench's Pareto chart (time against error,
// one series per shading mode, each point labelled by its tessellation), but nothing in it
// knows about shading. Drawn with the primitives of plot/page.h.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"
#include "plot/page.h"

namespace shadelab::plot {

struct ChartPoint {
    double x = 0.0, y = 0.0;
    std::string label; // drawn next to the marker (e.g. the tessellation "64"); may be empty
    // A spread drawn as a bar through the marker, e.g. a time's interquartile range: from low to
    // high on x, on y, or neither (NaN: none).
    double xLow = kNoValue, xHigh = kNoValue, yLow = kNoValue, yHigh = kNoValue;
    static constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
};

struct ChartSeries {
    std::string name; // in the legend; a series without a name has no legend entry
    Rgba8 color{0, 114, 178, 255};
    std::vector<ChartPoint> points;
    bool connect = true; // a line through the points in their order
    // The line's dashes: on and off lengths in pixels (empty: solid), so that a series that
    // runs along another stays visible, and variants (screen-space, mediump, auto) read as such.
    std::vector<double> dashes;
};

// The dashes of a variant's line.
inline const std::vector<double> kVariantDashes{7.0, 4.0};

struct ChartAxes {
    std::string title, xLabel, yLabel;
    bool logX = true, logY = false;
    // Ticks at the points' own x values (light counts, subdivisions measured), not at round
    // numbers between them.
    bool xTicksAtData = false;
    int width = 1200, height = 800; // at least 240 x 180
};

// One axis as drawn: its range (with padding) and where its ticks are.
struct ChartAxis {
    double min = 0.0, max = 1.0; // data units; min > 0 on a log axis
    bool log = false;
    std::vector<double> ticks;           // grid line and tick mark each
    std::vector<double> minorTicks;      // lighter grid lines (2..9 x 10^k on a log axis)
    std::vector<std::string> tickLabels; // one per tick; "" where left out to avoid overlap

    // 0 at min, 1 at max (log10 in between on a log axis); nullopt for a value the axis cannot
    // show (not finite, or <= 0 on a log axis).
    std::optional<double> fraction(double value) const;
};

// Where everything goes; drawChart draws exactly this.
struct ChartLayout {
    int width = 0, height = 0;
    // The plot area in pixel coordinates (x right, y down; pixel (i, j) spans i..i+1, j..j+1).
    double plotLeft = 0, plotTop = 0, plotRight = 0, plotBottom = 0;
    ChartAxis x, y;
    // What could not be drawn, e.g. "left out: 2 points with x <= 0 (log axis)". Drawn under
    // the chart as well.
    std::vector<std::string> notes;
    // Where each point's marker goes, series by series (nullopt: left out): its data position,
    // except that markers of different series that would cover each other (equal values) are
    // spread sideways, so that no series hides another.
    std::vector<std::vector<std::optional<std::pair<double, double>>>> markers;
    double markerRadius = 0.0;

    // The pixel position of a data point; nullopt where an axis cannot show it.
    std::optional<std::pair<double, double>> toPixel(double x, double y) const;
};

ChartLayout layoutChart(const ChartAxes& axes, const std::vector<ChartSeries>& series);

// The chart, on white: pixels (for a PNG) or an SVG document. Robust to empty input, a single
// point, equal values and values a log axis cannot show (left out and noted). Throws Error if
// the size is too small or the font or the chart module (plot/canvas.h) is missing.
Image drawChart(const ChartAxes& axes, const std::vector<ChartSeries>& series);
std::string drawChartSvg(const ChartAxes& axes, const std::vector<ChartSeries>& series);

// Distinguishable colours (Okabe and Ito's colour-blind-safe set), repeating after 8.
Rgba8 chartColor(std::size_t index);

} // namespace shadelab::plot
