#include "plot/chart.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "plot/axis_ticks.h"

namespace shadelab::plot {
namespace {

Rgba8 darker(Rgba8 color, double factor) {
    const auto scale = [factor](std::uint8_t c) {
        return static_cast<std::uint8_t>(std::lround(c * factor));
    };
    return {scale(color.r), scale(color.g), scale(color.b), color.a};
}

constexpr Rgba8 kTextColor{33, 33, 33, 255};
constexpr Rgba8 kNoteColor{110, 110, 110, 255};
constexpr Rgba8 kFrameColor{120, 120, 120, 255};
constexpr Rgba8 kGridColor{222, 222, 222, 255};
constexpr Rgba8 kMinorGridColor{241, 241, 241, 255};
struct DataRange {
    double min = 0.0, max = 0.0;
    bool any = false;
    void add(double v) {
        min = any ? std::min(min, v) : v;
        max = any ? std::max(max, v) : v;
        any = true;
    }
};

// The drawn range: the data's with 6% on either side, or one sensible span around a single
// value.
std::pair<double, double> paddedRange(const DataRange& data, bool log) {
    if (!data.any) return log ? std::pair{1.0, 100.0} : std::pair{0.0, 1.0};
    if (log) {
        const double lo = std::log10(data.min), hi = std::log10(data.max);
        const double pad = hi > lo ? 0.06 * (hi - lo) : 0.5;
        return {std::pow(10.0, lo - pad), std::pow(10.0, hi + pad)};
    }
    const double span = data.max - data.min;
    if (!(span > 0.0)) {
        const double pad = data.min != 0.0 ? 0.1 * std::abs(data.min) : 1.0;
        return {data.min - pad, data.max + pad};
    }
    const double pad = std::isfinite(span) ? 0.06 * span : 0.0;
    return {data.min - pad, data.max + pad};
}

std::string formatTick(double value, double step, bool log) {
    if (value == 0.0) return "0";
    const double magnitude = std::abs(value);
    if (log || magnitude >= 1e6 || magnitude < 1e-4) return fmt::format("{:g}", value);
    const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 10);
    return fmt::format("{:.{}f}", value, decimals);
}

// `atData`: the values to tick instead of round numbers (sorted, distinct); empty for round ones.
void fillAxisTicks(ChartAxis& axis, int targetCount, const std::vector<double>& atData = {}) {
    if (!atData.empty()) {
        axis.ticks = atData;
        for (double tick : axis.ticks)
            axis.tickLabels.push_back(fmt::format("{:g}", tick));
        return;
    }
    axis.ticks =
        axis.log ? logTicks(axis.min, axis.max) : linearTicks(axis.min, axis.max, targetCount);
    if (axis.log && std::log10(axis.max / axis.min) <= 6.0)
        axis.minorTicks = logMinorTicks(axis.min, axis.max, axis.ticks);
    const double step =
        axis.ticks.size() >= 2 ? axis.ticks[1] - axis.ticks[0] : std::abs(axis.max - axis.min);
    for (double tick : axis.ticks)
        axis.tickLabels.push_back(formatTick(tick, step, axis.log));
}

bool isDecade(double value) {
    const double exponent = std::log10(value);
    return std::abs(exponent - std::round(exponent)) < 1e-9;
}

// Leaves out tick labels until neighbours keep `spacing` pixels apart along the axis: first
// all but the decades on a log axis, then every other, third, ... label.
void thinTickLabels(ChartAxis& axis, const std::vector<std::pair<double, double>>& extents,
                    double spacing) {
    const auto fits = [&](const std::vector<bool>& shown) {
        double lastEnd = -1e300;
        for (std::size_t i = 0; i < extents.size(); ++i) {
            if (!shown[i]) continue;
            if (extents[i].first < lastEnd + spacing) return false;
            lastEnd = extents[i].second;
        }
        return true;
    };
    const std::size_t n = axis.ticks.size();
    std::vector<bool> shown(n, true);
    if (fits(shown)) return;
    if (axis.log) {
        std::vector<bool> decades(n);
        std::size_t count = 0;
        for (std::size_t i = 0; i < n; ++i)
            count += (decades[i] = isDecade(axis.ticks[i])) ? 1 : 0;
        if (count >= 2 && fits(decades)) shown = decades;
    }
    for (std::size_t every = 2; !fits(shown) && every <= n; ++every)
        for (std::size_t i = 0; i < n; ++i)
            shown[i] = i % every == 0;
    for (std::size_t i = 0; i < n; ++i)
        if (!shown[i]) axis.tickLabels[i].clear();
}

// ---- the chart's measures ----------------------------------------------------------------

struct ChartFonts {
    int base, title, axisLabel, tick, pointLabel, note;
    int gap, tickLength, margin;
    double lineWidth, markerRadius;
};

ChartFonts chartFonts(int width, int height) {
    const int base =
        std::clamp(static_cast<int>(std::lround(std::min(width, height) / 46.0)), 10, 40);
    const auto scaled = [&](double f) {
        return std::max(8, static_cast<int>(std::lround(base * f)));
    };
    return {base,
            scaled(1.35),
            scaled(1.1),
            scaled(0.9),
            scaled(0.8),
            scaled(0.8),
            std::max(4, base / 2),
            std::max(3, static_cast<int>(std::lround(base * 0.35))),
            base,
            std::max(1.5, base / 7.0),
            std::max(3.0, base * 0.36)};
}

int lineHeight(int size) {
    const auto [capHeight, descent] = fontMetrics(size);
    return static_cast<int>(std::ceil(capHeight + descent));
}

MarkerShape markerFor(std::size_t seriesIndex) {
    constexpr std::array shapes{MarkerShape::Circle, MarkerShape::Square, MarkerShape::Diamond,
                                MarkerShape::Triangle};
    return shapes[seriesIndex % shapes.size()];
}

struct Legend {
    std::vector<std::size_t> entries; // series with a name
    int width = 0, height = 0, rowHeight = 0, swatchWidth = 0, padding = 0;
};

Legend measureLegend(const std::vector<ChartSeries>& series, const ChartFonts& fonts) {
    Legend legend;
    int nameWidth = 0;
    const TextStyle style{.size = fonts.base};
    for (std::size_t i = 0; i < series.size(); ++i) {
        if (series[i].name.empty()) continue;
        legend.entries.push_back(i);
        nameWidth = std::max(nameWidth, measureText(series[i].name, 0, 0, style).width());
    }
    if (legend.entries.empty()) return legend;
    legend.padding = fonts.gap;
    legend.swatchWidth = static_cast<int>(std::lround(fonts.base * 2.2));
    legend.rowHeight = lineHeight(fonts.base) + fonts.gap;
    legend.width = 2 * legend.padding + legend.swatchWidth + fonts.gap + nameWidth;
    legend.height =
        2 * legend.padding + legend.rowHeight * static_cast<int>(legend.entries.size()) - fonts.gap;
    return legend;
}

std::string pointsText(std::size_t count) {
    return count == 1 ? "1 point" : fmt::format("{} points", count);
}

// The markers' centres: each point's pixel, and where markers of different series would cover
// each other (closer than a marker's radius), the group is spread sideways in series order,
// a marker's width and a bit apart, centred on the data.
void placeMarkers(ChartLayout& layout, const std::vector<ChartSeries>& series, double radius) {
    layout.markerRadius = radius;
    layout.markers.assign(series.size(), {});
    struct Placed {
        std::size_t series, index;
        double x, y;
    };
    std::vector<std::vector<Placed>> groups;
    for (std::size_t s = 0; s < series.size(); ++s) {
        layout.markers[s].assign(series[s].points.size(), std::nullopt);
        for (std::size_t i = 0; i < series[s].points.size(); ++i) {
            const auto pixel = layout.toPixel(series[s].points[i].x, series[s].points[i].y);
            if (!pixel) continue;
            const Placed p{s, i, pixel->first, pixel->second};
            const auto covers = [&](const std::vector<Placed>& group) {
                return std::none_of(group.begin(), group.end(),
                                    [&](const Placed& q) { return q.series == s; }) &&
                       std::abs(group.front().x - p.x) < radius &&
                       std::abs(group.front().y - p.y) < radius;
            };
            const auto group = std::find_if(groups.begin(), groups.end(), covers);
            if (group != groups.end())
                group->push_back(p);
            else
                groups.push_back({p});
        }
    }
    const double spacing = 2.0 * radius + 2.0;
    for (const std::vector<Placed>& group : groups)
        for (std::size_t k = 0; k < group.size(); ++k) {
            const double offset =
                (static_cast<double>(k) - static_cast<double>(group.size() - 1) / 2.0) * spacing;
            layout.markers[group[k].series][group[k].index] =
                std::pair{group.front().x + offset, group.front().y};
        }
}

// ---- the layout's steps ---------------------------------------------------------------------

// The points counted before the layout: the ranges of those shown, and how many are left out.
struct PointCensus {
    DataRange xs, ys;
    std::vector<double> xValues; // of the points shown, for xTicksAtData
    std::size_t total = 0, notFinite = 0, xNotPositive = 0, yNotPositive = 0;
};

PointCensus countPoints(const ChartAxes& axes, const std::vector<ChartSeries>& series) {
    PointCensus c;
    // A spread's end widens the range where the axis can show it.
    const auto addSpread = [](DataRange& range, double v, bool log) {
        if (std::isfinite(v) && (!log || v > 0.0)) range.add(v);
    };
    for (const ChartSeries& s : series)
        for (const ChartPoint& p : s.points) {
            ++c.total;
            if (!std::isfinite(p.x) || !std::isfinite(p.y))
                ++c.notFinite;
            else if (axes.logX && !(p.x > 0.0))
                ++c.xNotPositive;
            else if (axes.logY && !(p.y > 0.0))
                ++c.yNotPositive;
            else {
                c.xs.add(p.x), c.ys.add(p.y);
                c.xValues.push_back(p.x);
                addSpread(c.xs, p.xLow, axes.logX), addSpread(c.xs, p.xHigh, axes.logX);
                addSpread(c.ys, p.yLow, axes.logY), addSpread(c.ys, p.yHigh, axes.logY);
            }
        }
    std::sort(c.xValues.begin(), c.xValues.end());
    c.xValues.erase(std::unique(c.xValues.begin(), c.xValues.end()), c.xValues.end());
    return c;
}

void noteLeftOut(std::vector<std::string>& notes, const PointCensus& c) {
    if (c.total == 0)
        notes.push_back("no data");
    else if (!c.xs.any)
        notes.push_back("no point can be shown");
    if (c.notFinite)
        notes.push_back(fmt::format("left out: {} not finite", pointsText(c.notFinite)));
    if (c.xNotPositive)
        notes.push_back(
            fmt::format("left out: {} with x <= 0 (log axis)", pointsText(c.xNotPositive)));
    if (c.yNotPositive)
        notes.push_back(
            fmt::format("left out: {} with y <= 0 (log axis)", pointsText(c.yNotPositive)));
}

void fillAxes(ChartLayout& layout, const ChartAxes& axes, const PointCensus& c) {
    layout.x.log = axes.logX;
    layout.y.log = axes.logY;
    std::tie(layout.x.min, layout.x.max) = paddedRange(c.xs, axes.logX);
    std::tie(layout.y.min, layout.y.max) = paddedRange(c.ys, axes.logY);
    fillAxisTicks(layout.x, std::clamp(axes.width / 160, 3, 10),
                  axes.xTicksAtData ? c.xValues : std::vector<double>{});
    fillAxisTicks(layout.y, std::clamp(axes.height / 110, 3, 10));
}

// The room the tick labels take beside the plot: the widest y label, half the last x label.
struct TickLabelRoom {
    int yTickWidth = 0, lastXTickHalf = 0;
};

TickLabelRoom measureTickLabels(const ChartLayout& layout, const ChartFonts& f) {
    const TextStyle tickStyle{.size = f.tick};
    TickLabelRoom room;
    for (const std::string& label : layout.y.tickLabels)
        room.yTickWidth = std::max(room.yTickWidth, measureText(label, 0, 0, tickStyle).width());
    if (!layout.x.tickLabels.empty())
        room.lastXTickHalf =
            measureText(layout.x.tickLabels.back(), 0, 0, tickStyle).width() / 2 + 1;
    return room;
}

// The plot's box: the page less the margins, the title, the axes' labels, the notes and the
// legend.
void placePlot(ChartLayout& layout, const ChartAxes& axes, const std::vector<ChartSeries>& series,
               const ChartFonts& f) {
    const TickLabelRoom room = measureTickLabels(layout, f);
    const Legend legend = measureLegend(series, f);
    const int top = f.margin + (axes.title.empty() ? f.gap : lineHeight(f.title) + f.gap * 2);
    const int left = f.margin + (axes.yLabel.empty() ? 0 : lineHeight(f.axisLabel) + f.gap) +
                     room.yTickWidth + f.gap + f.tickLength;
    const int notesHeight =
        static_cast<int>(layout.notes.size()) * (lineHeight(f.note) + f.gap / 2);
    const int bottom = f.tickLength + f.gap + lineHeight(f.tick) +
                       (axes.xLabel.empty() ? 0 : f.gap * 2 + lineHeight(f.axisLabel)) +
                       (notesHeight ? f.gap + notesHeight : 0) + f.margin;
    const int right =
        f.margin + std::max(room.lastXTickHalf, legend.width ? legend.width + 2 * f.gap : 0);
    layout.plotLeft = left;
    layout.plotTop = top;
    layout.plotRight = axes.width - right;
    layout.plotBottom = axes.height - bottom;
    if (layout.plotRight - layout.plotLeft < 60 || layout.plotBottom - layout.plotTop < 60)
        throw Error("chart: {}x{} pixels leaves no room for the plot beside its labels", axes.width,
                    axes.height);
}

// Each x tick label's span in pixels along the axis, left to right.
std::vector<std::pair<double, double>> xTickExtents(const ChartLayout& layout,
                                                    const ChartFonts& f) {
    const TextStyle tickStyle{.size = f.tick};
    std::vector<std::pair<double, double>> extents;
    for (std::size_t i = 0; i < layout.x.ticks.size(); ++i) {
        const double centre = layout.toPixel(layout.x.ticks[i], layout.y.min)->first;
        const double half = measureText(layout.x.tickLabels[i], 0, 0, tickStyle).width() / 2.0;
        extents.emplace_back(centre - half, centre + half);
    }
    return extents;
}

// Each y tick label's span in pixels along the axis, top to bottom.
std::vector<std::pair<double, double>> yTickExtents(const ChartLayout& layout,
                                                    const ChartFonts& f) {
    std::vector<std::pair<double, double>> extents;
    const double tickHeight = lineHeight(f.tick);
    for (std::size_t i = layout.y.ticks.size(); i-- > 0;) { // top to bottom
        const double centre = layout.toPixel(layout.x.min, layout.y.ticks[i])->second;
        extents.emplace_back(centre - tickHeight / 2, centre + tickHeight / 2);
    }
    return extents;
}

// thinTickLabels on an axis whose extents run the other way round (y: top to bottom).
void thinTickLabelsReversed(ChartAxis& axis, const std::vector<std::pair<double, double>>& extents,
                            double spacing) {
    std::reverse(axis.tickLabels.begin(), axis.tickLabels.end());
    std::reverse(axis.ticks.begin(), axis.ticks.end());
    thinTickLabels(axis, extents, spacing);
    std::reverse(axis.tickLabels.begin(), axis.tickLabels.end());
    std::reverse(axis.ticks.begin(), axis.ticks.end());
}

// Tick labels that would touch their neighbours are left out.
void thinAxesTickLabels(ChartLayout& layout, const ChartFonts& f) {
    const std::vector<std::pair<double, double>> xExtents = xTickExtents(layout, f);
    const std::vector<std::pair<double, double>> yExtents = yTickExtents(layout, f);
    thinTickLabels(layout.x, xExtents, f.gap * 1.5);
    thinTickLabelsReversed(layout.y, yExtents, f.gap * 0.5);
}

} // namespace

// ---- public: palette, axes -----------------------------------------------------------------

Rgba8 chartColor(std::size_t index) {
    // Okabe & Ito (2008), "Color Universal Design"; their yellow is left out (unreadable on white).
    constexpr std::array<Rgba8, 8> palette{{{0, 114, 178, 255},
                                            {213, 94, 0, 255},
                                            {0, 158, 115, 255},
                                            {204, 121, 167, 255},
                                            {230, 159, 0, 255},
                                            {86, 180, 233, 255},
                                            {0, 0, 0, 255},
                                            {140, 86, 75, 255}}};
    return palette[index % palette.size()];
}

std::optional<double> ChartAxis::fraction(double value) const {
    if (!std::isfinite(value)) return std::nullopt;
    double f;
    if (log) {
        if (!(value > 0.0)) return std::nullopt;
        f = std::log10(value / min) / std::log10(max / min);
    } else {
        // Halves so that a range of +-1e308 does not overflow.
        f = (value / 2 - min / 2) / (max / 2 - min / 2);
    }
    if (!std::isfinite(f)) return std::nullopt;
    return f;
}

std::optional<std::pair<double, double>> ChartLayout::toPixel(double px, double py) const {
    const auto fx = x.fraction(px), fy = y.fraction(py);
    if (!fx || !fy) return std::nullopt;
    return std::pair{plotLeft + *fx * (plotRight - plotLeft),
                     plotBottom - *fy * (plotBottom - plotTop)};
}

// ---- public: layout and drawing ----------------------------------------------------------

ChartLayout layoutChart(const ChartAxes& axes, const std::vector<ChartSeries>& series) {
    if (axes.width < 240 || axes.height < 180)
        throw Error("chart: {}x{} pixels is too small (at least 240x180)", axes.width, axes.height);
    ChartLayout layout;
    layout.width = axes.width;
    layout.height = axes.height;
    const PointCensus census = countPoints(axes, series);
    noteLeftOut(layout.notes, census);
    fillAxes(layout, axes, census);
    const ChartFonts f = chartFonts(axes.width, axes.height);
    placePlot(layout, axes, series, f);
    thinAxesTickLabels(layout, f);
    placeMarkers(layout, series, f.markerRadius);
    return layout;
}

namespace {

struct PlacedPoint {
    double x, y;
    std::size_t series, index;
};

using Segments = std::vector<std::pair<PlacedPoint, PlacedPoint>>;
using PixelSamples = std::vector<std::pair<double, double>>;

// The boxes the markers cover, `radius` around each centre.
std::vector<PixelBox> markerBoxes(const std::vector<PlacedPoint>& points, double radius) {
    std::vector<PixelBox> boxes;
    for (const PlacedPoint& p : points)
        boxes.push_back(
            {static_cast<int>(std::floor(p.x - radius)), static_cast<int>(std::floor(p.y - radius)),
             static_cast<int>(std::ceil(p.x + radius)), static_cast<int>(std::ceil(p.y + radius))});
    return boxes;
}

// Lines as samples every few pixels; a label over a line is legible (halo) but worse.
PixelSamples sampleLines(const Segments& segments) {
    PixelSamples samples;
    for (const auto& [a, b] : segments) {
        const double length = std::hypot(b.x - a.x, b.y - a.y);
        const int steps = std::max(1, static_cast<int>(length / 3.0));
        for (int i = 0; i <= steps; ++i) {
            const double t = static_cast<double>(i) / steps;
            samples.emplace_back(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
        }
    }
    return samples;
}

// The label's top left corners to try around its marker, `d` away, the preferred first.
std::array<std::pair<double, double>, 8> labelCorners(const PlacedPoint& p, double w, double h,
                                                      double d) {
    const double diagonal = d * 0.75;
    return {{
        {p.x + diagonal, p.y - diagonal - h}, // upper right
        {p.x + diagonal, p.y + diagonal},     // lower right
        {p.x - diagonal - w, p.y - diagonal - h},
        {p.x - diagonal - w, p.y + diagonal},
        {p.x + d, p.y - h / 2}, // right
        {p.x - d - w, p.y - h / 2},
        {p.x - w / 2, p.y - d - h}, // above
        {p.x - w / 2, p.y + d},
    }};
}

// What a label's box at the `rank`-th corner costs: leaving the plot, covering markers and
// labels (by the area covered), crossing lines, and a little for each rank down.
double labelCost(const PixelBox& box, std::size_t rank, const PixelBox& plot,
                 const std::vector<PixelBox>& taken, const PixelSamples& lineSamples) {
    double cost = 0.1 * static_cast<double>(rank);
    if (box.x0 < plot.x0 || box.y0 < plot.y0 || box.x1 > plot.x1 || box.y1 > plot.y1)
        cost += 1000.0;
    for (const PixelBox& other : taken)
        if (box.overlaps(other)) {
            const int ow = std::min(box.x1, other.x1) - std::max(box.x0, other.x0);
            const int oh = std::min(box.y1, other.y1) - std::max(box.y0, other.y0);
            cost += 10.0 + ow * oh;
        }
    for (const auto& [sx, sy] : lineSamples)
        if (sx >= box.x0 && sx < box.x1 && sy >= box.y0 && sy < box.y1) cost += 3.0;
    return cost;
}

// The cheapest of the corners' boxes (a pixel larger than the text all round).
PixelBox bestLabelBox(const std::array<std::pair<double, double>, 8>& corners, const PixelBox& size,
                      const PixelBox& plot, const std::vector<PixelBox>& taken,
                      const PixelSamples& lineSamples) {
    double bestCost = 1e300;
    PixelBox best;
    for (std::size_t c = 0; c < corners.size(); ++c) {
        const int x0 = static_cast<int>(std::lround(corners[c].first));
        const int y0 = static_cast<int>(std::lround(corners[c].second));
        const PixelBox box{x0 - 1, y0 - 1, x0 + size.width() + 1, y0 + size.height() + 1};
        const double cost = labelCost(box, c, plot, taken, lineSamples);
        if (cost < bestCost) bestCost = cost, best = box;
    }
    return best;
}

// Picks, for each point label, the spot around its marker that covers the fewest other
// markers, labels and lines, staying inside the plot; prefers the upper right.
void drawPointLabels(Page& page, const ChartLayout& layout, const std::vector<ChartSeries>& series,
                     const std::vector<PlacedPoint>& points, const Segments& segments,
                     const ChartFonts& f) {
    const double radius = f.markerRadius + 1.5;
    std::vector<PixelBox> taken = markerBoxes(points, radius);
    const PixelSamples lineSamples = sampleLines(segments);
    const PixelBox plot{static_cast<int>(layout.plotLeft), static_cast<int>(layout.plotTop),
                        static_cast<int>(layout.plotRight), static_cast<int>(layout.plotBottom)};
    const double d = radius + 2.0;
    for (const PlacedPoint& p : points) {
        const std::string& text = series[p.series].points[p.index].label;
        if (text.empty()) continue;
        const TextStyle style{
            .size = f.pointLabel, .color = darker(series[p.series].color, 0.75), .halo = kWhite};
        const PixelBox size = measureText(text, 0, 0, style);
        const double w = size.width(), h = size.height();
        const PixelBox best =
            bestLabelBox(labelCorners(p, w, h, d), size, plot, taken, lineSamples);
        // measureText(.., 0, 0) puts the box's corner at (0, 0) plus an offset: keep it.
        drawText(page, text, best.x0 + 1 - size.x0, best.y0 + 1 - size.y0, style);
        taken.push_back(best);
    }
}

} // namespace

namespace {

// Grid lines on pixel centres, so that they are one crisp pixel wide.
double crisp(double v) { return std::floor(v) + 0.5; }

void drawMinorGrid(Page& page, const ChartLayout& layout) {
    for (double v : layout.x.minorTicks) {
        const double px = crisp(layout.toPixel(v, layout.y.min)->first);
        drawLine(page, px, layout.plotTop, px, layout.plotBottom, 1.0, kMinorGridColor);
    }
    for (double v : layout.y.minorTicks) {
        const double py = crisp(layout.toPixel(layout.x.min, v)->second);
        drawLine(page, layout.plotLeft, py, layout.plotRight, py, 1.0, kMinorGridColor);
    }
}

// Each x tick: its grid line, its tick below the plot, its label under that.
void drawXTicks(Page& page, const ChartLayout& layout, const ChartFonts& f) {
    const double top = layout.plotTop, bottom = layout.plotBottom;
    const TextStyle xTickStyle{.size = f.tick, .color = kTextColor, .alignX = TextAlign::Center};
    for (std::size_t i = 0; i < layout.x.ticks.size(); ++i) {
        const double px = crisp(layout.toPixel(layout.x.ticks[i], layout.y.min)->first);
        drawLine(page, px, top, px, bottom, 1.0, kGridColor);
        drawLine(page, px, bottom, px, bottom + f.tickLength, 1.0, kFrameColor);
        drawText(page, layout.x.tickLabels[i], static_cast<int>(px),
                 static_cast<int>(bottom) + f.tickLength + f.gap, xTickStyle);
    }
}

// Each y tick: its grid line, its tick left of the plot, its label left of that.
void drawYTicks(Page& page, const ChartLayout& layout, const ChartFonts& f) {
    const double left = layout.plotLeft, right = layout.plotRight;
    const TextStyle yTickStyle{
        .size = f.tick, .color = kTextColor, .alignX = TextAlign::End, .alignY = TextAlign::Center};
    for (std::size_t i = 0; i < layout.y.ticks.size(); ++i) {
        const double py = crisp(layout.toPixel(layout.x.min, layout.y.ticks[i])->second);
        drawLine(page, left, py, right, py, 1.0, kGridColor);
        drawLine(page, left - f.tickLength, py, left, py, 1.0, kFrameColor);
        drawText(page, layout.y.tickLabels[i], static_cast<int>(left) - f.tickLength - f.gap,
                 static_cast<int>(py), yTickStyle);
    }
}

void drawPlotFrame(Page& page, const ChartLayout& layout) {
    outlineBox(page,
               {static_cast<int>(layout.plotLeft), static_cast<int>(layout.plotTop),
                static_cast<int>(layout.plotRight) + 1, static_cast<int>(layout.plotBottom) + 1},
               kFrameColor);
}

// Below the plot's x tick labels: the x axis's label, then the layout's notes.
void drawXLabelAndNotes(Page& page, const ChartLayout& layout, const ChartAxes& axes,
                        const ChartFonts& f) {
    const int plotCentreX = static_cast<int>((layout.plotLeft + layout.plotRight) / 2);
    int below = static_cast<int>(layout.plotBottom) + f.tickLength + f.gap + lineHeight(f.tick);
    if (!axes.xLabel.empty()) {
        below += f.gap * 2;
        drawText(page, axes.xLabel, plotCentreX, below,
                 {.size = f.axisLabel, .color = kTextColor, .alignX = TextAlign::Center});
        below += lineHeight(f.axisLabel);
    }
    below += f.gap;
    for (const std::string& note : layout.notes) {
        drawText(page, note, static_cast<int>(layout.plotLeft), below,
                 {.size = f.note, .color = kNoteColor});
        below += lineHeight(f.note) + f.gap / 2;
    }
}

// The y axis's label, upright along the left margin, and the title above the plot.
void drawYLabelAndTitle(Page& page, const ChartLayout& layout, const ChartAxes& axes,
                        const ChartFonts& f) {
    const int plotCentreX = static_cast<int>((layout.plotLeft + layout.plotRight) / 2);
    if (!axes.yLabel.empty())
        drawText(page, axes.yLabel, f.margin,
                 static_cast<int>((layout.plotTop + layout.plotBottom) / 2),
                 {.size = f.axisLabel,
                  .color = kTextColor,
                  .alignX = TextAlign::Start,
                  .alignY = TextAlign::Center,
                  .vertical = true});
    if (!axes.title.empty())
        drawText(page, axes.title, plotCentreX, f.margin,
                 {.size = f.title, .color = kTextColor, .alignX = TextAlign::Center});
}

// The series' shown points at their markers' centres, and the lines between those connected.
struct SeriesPixels {
    std::vector<PlacedPoint> points;
    Segments segments;
};

SeriesPixels placeSeries(const ChartLayout& layout, const std::vector<ChartSeries>& series) {
    SeriesPixels placed;
    for (std::size_t s = 0; s < series.size(); ++s) {
        std::optional<PlacedPoint> previous;
        for (std::size_t i = 0; i < series[s].points.size(); ++i) {
            const auto& pixel = layout.markers[s][i];
            if (!pixel) continue; // left out and noted by the layout
            const PlacedPoint p{pixel->first, pixel->second, s, i};
            if (series[s].connect && previous) placed.segments.emplace_back(*previous, p);
            placed.points.push_back(p);
            previous = p;
        }
    }
    return placed;
}

void drawSeriesLines(Page& page, const Segments& segments, const std::vector<ChartSeries>& series,
                     const ChartFonts& f) {
    for (const auto& [a, b] : segments)
        drawLine(page, a.x, a.y, b.x, b.y, f.lineWidth, series[a.series].color,
                 series[a.series].dashes);
}

// A point's spreads: a bar with end caps through the marker, on the marker's own (spread)
// position. Each bar drawn is added to `obstacles`, which the point labels avoid as they avoid
// the lines.
void drawSpread(Page& page, const ChartLayout& layout, const std::vector<ChartSeries>& series,
                const PlacedPoint& p, const ChartFonts& f, Segments& obstacles) {
    const double cap = f.markerRadius;
    const ChartPoint& point = series[p.series].points[p.index];
    const Rgba8 color = darker(series[p.series].color, 0.85);
    const auto bar = [&](double x0, double y0, double x1, double y1) {
        drawLine(page, x0, y0, x1, y1, f.lineWidth * 0.8, color);
        obstacles.emplace_back(PlacedPoint{x0, y0, p.series, p.index},
                               PlacedPoint{x1, y1, p.series, p.index});
    };
    const auto data = layout.toPixel(point.x, point.y);
    if (const auto lo = layout.toPixel(point.xLow, point.y),
        hi = layout.toPixel(point.xHigh, point.y);
        data && lo && hi) {
        const double shift = p.x - data->first; // the marker's sideways spread
        bar(lo->first + shift, p.y, hi->first + shift, p.y);
        for (double end : {lo->first + shift, hi->first + shift})
            bar(end, p.y - cap, end, p.y + cap);
    }
    if (const auto lo = layout.toPixel(point.x, point.yLow),
        hi = layout.toPixel(point.x, point.yHigh);
        data && lo && hi) {
        bar(p.x, lo->second, p.x, hi->second);
        for (double end : {lo->second, hi->second})
            bar(p.x - cap, end, p.x + cap, end);
    }
}

void drawMarkers(Page& page, const std::vector<PlacedPoint>& points,
                 const std::vector<ChartSeries>& series, const ChartFonts& f) {
    for (const PlacedPoint& p : points)
        drawMarker(page, p.x, p.y, f.markerRadius, markerFor(p.series), series[p.series].color,
                   kWhite);
}

// The legend, outside the plot on the right, so it never hides data.
void drawLegend(Page& page, const ChartLayout& layout, const std::vector<ChartSeries>& series,
                const ChartFonts& f) {
    const Legend legend = measureLegend(series, f);
    if (legend.entries.empty()) return;
    const int x0 = static_cast<int>(layout.plotRight) + 2 * f.gap,
              y0 = static_cast<int>(layout.plotTop);
    outlineBox(page, {x0, y0, x0 + legend.width, y0 + legend.height}, kGridColor);
    for (std::size_t row = 0; row < legend.entries.size(); ++row) {
        const ChartSeries& s = series[legend.entries[row]];
        const int rowTop = y0 + legend.padding + static_cast<int>(row) * legend.rowHeight;
        const double centreY = rowTop + lineHeight(f.base) / 2.0;
        const double swatchLeft = x0 + legend.padding,
                     swatchRight = swatchLeft + legend.swatchWidth;
        if (s.connect)
            drawLine(page, swatchLeft, centreY, swatchRight, centreY, f.lineWidth, s.color,
                     s.dashes);
        drawMarker(page, (swatchLeft + swatchRight) / 2, centreY, f.markerRadius,
                   markerFor(legend.entries[row]), s.color, kWhite);
        drawText(page, s.name, static_cast<int>(swatchRight) + f.gap,
                 static_cast<int>(std::lround(centreY)),
                 {.size = f.base, .color = kTextColor, .alignY = TextAlign::Center});
    }
}

void drawChartOn(Page& page, const ChartLayout& layout, const ChartAxes& axes,
                 const std::vector<ChartSeries>& series) {
    const ChartFonts f = chartFonts(axes.width, axes.height);
    drawMinorGrid(page, layout);
    drawXTicks(page, layout, f);
    drawYTicks(page, layout, f);
    drawPlotFrame(page, layout);

    // Labels, title and notes.
    drawXLabelAndNotes(page, layout, axes, f);
    drawYLabelAndTitle(page, layout, axes, f);

    // Series: all lines first, then all markers on top, then the labels around them.
    const SeriesPixels placed = placeSeries(layout, series);
    drawSeriesLines(page, placed.segments, series, f);
    Segments obstacles = placed.segments;
    for (const PlacedPoint& p : placed.points)
        drawSpread(page, layout, series, p, f, obstacles);
    drawMarkers(page, placed.points, series, f);
    drawPointLabels(page, layout, series, placed.points, obstacles, f);

    drawLegend(page, layout, series, f);
}

} // namespace

Image drawChart(const ChartAxes& axes, const std::vector<ChartSeries>& series) {
    const ChartLayout layout =
        layoutChart(axes, series); // its refusals (too small) before the page is made
    Page page(axes.width, axes.height, CanvasKind::Raster);
    drawChartOn(page, layout, axes, series);
    return page.raster();
}

std::string drawChartSvg(const ChartAxes& axes, const std::vector<ChartSeries>& series) {
    const ChartLayout layout = layoutChart(axes, series);
    Page page(axes.width, axes.height, CanvasKind::Svg);
    drawChartOn(page, layout, axes, series);
    return page.svg();
}

} // namespace shadelab::plot
