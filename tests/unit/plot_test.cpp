// The charts (plot/): tick values, the chart's layout and pixels, text, SVG, the cairo module.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "plot/axis_ticks.h"
#include "plot/chart.h"
#include "support/page_probes.h"

namespace shadelab::plot {
namespace {

void expectFiniteAxis(const ChartAxis& axis) {
    EXPECT_TRUE(std::isfinite(axis.min));
    EXPECT_TRUE(std::isfinite(axis.max));
    EXPECT_LT(axis.min, axis.max);
    if (axis.log) {
        EXPECT_GT(axis.min, 0.0);
    }
    EXPECT_EQ(axis.ticks.size(), axis.tickLabels.size());
    for (double tick : axis.ticks) {
        EXPECT_TRUE(std::isfinite(tick));
        EXPECT_TRUE(axis.fraction(tick).has_value());
    }
}

// ---- ticks -------------------------------------------------------------------------------

TEST(ChartTicks, LogAxisOfTwoAndAHalfDecadesHasOneTwoFive) {
    const std::vector<double> ticks = logTicks(3.0, 700.0);
    const std::vector<double> expected{5, 10, 20, 50, 100, 200, 500};
    ASSERT_EQ(ticks.size(), expected.size());
    for (std::size_t i = 0; i < ticks.size(); ++i)
        EXPECT_DOUBLE_EQ(ticks[i], expected[i]);
}

TEST(ChartTicks, LogAxisOfManyDecadesHasDecadesOnly) {
    const std::vector<double> ticks = logTicks(0.005, 20000.0);
    const std::vector<double> expected{0.01, 0.1, 1, 10, 100, 1000, 10000};
    ASSERT_EQ(ticks.size(), expected.size());
    for (std::size_t i = 0; i < ticks.size(); ++i)
        EXPECT_DOUBLE_EQ(ticks[i], expected[i]);
    // Forty decades: every n-th decade, a handful of ticks rather than forty.
    const std::vector<double> wide = logTicks(1e-20, 1e20);
    EXPECT_GE(wide.size(), 4u);
    EXPECT_LE(wide.size(), 12u);
    for (double v : wide)
        EXPECT_NEAR(std::log10(v), std::round(std::log10(v)), 1e-9);
}

TEST(ChartTicks, NarrowLogRangeFallsBackToLinearTicks) {
    const std::vector<double> ticks = logTicks(2.1, 4.9); // no 1-2-5 value but 2... none inside
    ASSERT_GE(ticks.size(), 2u);
    for (double v : ticks) {
        EXPECT_GE(v, 2.1);
        EXPECT_LE(v, 4.9);
    }
    EXPECT_TRUE(logTicks(0.0, 10.0).empty()); // no log axis through 0
    EXPECT_TRUE(logTicks(-5.0, 10.0).empty());
}

TEST(ChartTicks, LinearStepsAreOneTwoOrFiveTimesAPowerOfTen) {
    std::vector<double> ticks = linearTicks(0.0, 1.0, 6);
    ASSERT_EQ(ticks.size(), 6u);
    for (std::size_t i = 0; i < ticks.size(); ++i)
        EXPECT_NEAR(ticks[i], 0.2 * static_cast<double>(i), 1e-12);

    ticks = linearTicks(-3.7, 12.2, 6);
    const std::vector<double> expected{-2, 0, 2, 4, 6, 8, 10, 12};
    ASSERT_EQ(ticks.size(), expected.size());
    for (std::size_t i = 0; i < ticks.size(); ++i)
        EXPECT_DOUBLE_EQ(ticks[i], expected[i]);

    for (auto [lo, hi] :
         {std::pair{0.013, 0.0171}, std::pair{-1e6, 3e7}, std::pair{1.0, 1.0 + 1e-9}}) {
        ticks = linearTicks(lo, hi, 6);
        ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
        const double step = ticks[1] - ticks[0];
        const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
        EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                    std::abs(mantissa - 5) < 1e-6 || std::abs(mantissa - 10) < 1e-6)
            << step;
        EXPECT_GE(ticks.front(), lo);
        EXPECT_LE(ticks.back(), hi);
    }
    EXPECT_EQ(linearTicks(3.0, 3.0).size(), 1u); // no range: the value itself
}

// ---- the chart ---------------------------------------------------------------------------

ChartSeries series(std::string name, Rgba8 colour, std::vector<ChartPoint> points,
                   bool connect = true) {
    ChartSeries s;
    s.name = std::move(name);
    s.color = colour;
    s.points = std::move(points);
    s.connect = connect;
    return s;
}

TEST(ChartPixels, APointLandsWhereTheAxisMappingPutsIt) {
    const Rgba8 colour = chartColor(1);
    const std::vector<ChartSeries> data{
        series("phong", colour, {{1, 10, "8"}, {100, 30, "128"}, {10, 20, "32"}})};
    ChartAxes axes;
    axes.title = "time against error";
    axes.xLabel = "ms";
    axes.yLabel = "RMSE";
    const ChartLayout layout = layoutChart(axes, data);
    const Image image = drawChart(axes, data);
    ASSERT_EQ(image.width(), axes.width);
    ASSERT_EQ(image.height(), axes.height);
    // The range covers the data with room to spare.
    EXPECT_LT(layout.x.min, 1.0);
    EXPECT_GT(layout.x.max, 100.0);
    EXPECT_LT(layout.y.min, 10.0);
    EXPECT_GT(layout.y.max, 30.0);
    for (const ChartPoint& p : data[0].points) {
        // The mapping worked out here: log10 across x, linear up y.
        const double fx = std::log10(p.x / layout.x.min) / std::log10(layout.x.max / layout.x.min);
        const double fy = (p.y - layout.y.min) / (layout.y.max - layout.y.min);
        const double px = layout.plotLeft + fx * (layout.plotRight - layout.plotLeft);
        const double py = layout.plotBottom - fy * (layout.plotBottom - layout.plotTop);
        const auto mapped = layout.toPixel(p.x, p.y);
        ASSERT_TRUE(mapped);
        EXPECT_NEAR(mapped->first, px, 1e-9);
        EXPECT_NEAR(mapped->second, py, 1e-9);
        EXPECT_GT(px, layout.plotLeft);
        EXPECT_LT(px, layout.plotRight);
        EXPECT_EQ(pixelAt(image, {px, py}), colour) << "no marker at " << p.x << ", " << p.y;
    }
    // On a log axis 10 lies halfway between 1 and 100; 20 is halfway between 10 and 30 on y.
    const auto a = *layout.toPixel(1, 10), b = *layout.toPixel(100, 30),
               mid = *layout.toPixel(10, 20);
    EXPECT_NEAR(mid.first, (a.first + b.first) / 2, 1e-6);
    EXPECT_NEAR(mid.second, (a.second + b.second) / 2, 1e-6);
    EXPECT_LT(b.second, a.second); // larger y is higher up
    // Off the plot there is no marker colour: the legend's swatch is right of the plot.
    const PixelBox leftMargin{0, 0, static_cast<int>(layout.plotLeft) - 1, image.height()};
    EXPECT_EQ(countPixels(image, leftMargin, [&](Rgba8 p) { return p == colour; }), 0);
    const PixelBox legendArea{static_cast<int>(layout.plotRight) + 1, 0, image.width(),
                              image.height() / 2};
    EXPECT_GT(countPixels(image, legendArea, [&](Rgba8 p) { return p == colour; }), 20);
}

TEST(ChartPixels, LinesJoinThePointsInTheirOrder) {
    const Rgba8 colour{200, 0, 0, 255};
    // A -> B -> C; A to C is not a segment, and its midpoint is on neither A-B nor B-C.
    const std::vector<ChartPoint> points{{1, 1, ""}, {100, 3, ""}, {10, 1, ""}};
    ChartAxes axes;
    const ChartLayout layout = layoutChart(axes, {series("s", colour, points)});
    const auto a = *layout.toPixel(1, 1), b = *layout.toPixel(100, 3), c = *layout.toPixel(10, 1);
    const auto midpoint = [](std::pair<double, double> p, std::pair<double, double> q) {
        return std::pair{(p.first + q.first) / 2, (p.second + q.second) / 2};
    };
    const Image connected = drawChart(axes, {series("s", colour, points)});
    EXPECT_LE(channelDistance(pixelAt(connected, midpoint(a, b)), colour), 12);
    EXPECT_LE(channelDistance(pixelAt(connected, midpoint(b, c)), colour), 12);
    EXPECT_GT(channelDistance(pixelAt(connected, midpoint(a, c)), colour), 100);

    const Image scattered = drawChart(axes, {series("s", colour, points, false)});
    EXPECT_GT(channelDistance(pixelAt(scattered, midpoint(a, b)), colour), 100);
    EXPECT_EQ(pixelAt(scattered, a), colour); // the markers stay
}

TEST(ChartPixels, PointLabelsDrawBesideTheirMarkers) {
    const Rgba8 colour = chartColor(0);
    ChartAxes axes;
    const std::vector<ChartPoint> points{{1, 1, "64"}, {10, 2, "256"}};
    const Image labelled = drawChart(axes, {series("s", colour, points)});
    std::vector<ChartPoint> bare = points;
    for (ChartPoint& p : bare)
        p.label.clear();
    const Image unlabelled = drawChart(axes, {series("s", colour, bare)});
    const ChartLayout layout = layoutChart(axes, {series("s", colour, points)});
    for (const ChartPoint& p : points) {
        const auto [x, y] = *layout.toPixel(p.x, p.y);
        const PixelBox around{static_cast<int>(x) - 60, static_cast<int>(y) - 40,
                              static_cast<int>(x) + 60, static_cast<int>(y) + 40};
        int changed = 0;
        for (int py = around.y0; py < around.y1; ++py)
            for (int px = around.x0; px < around.x1; ++px)
                changed += labelled.at(px, py) != unlabelled.at(px, py);
        EXPECT_GT(changed, 20) << "no label near " << p.label;
        EXPECT_EQ(pixelAt(labelled, {x, y}), colour) << "the label covers its marker";
    }
}

// The box shadelab measures for a text (what the labels' placement and the layout avoid) is
// where cairo draws it.
TEST(ChartText, TextChangesPixelsInsideItsBoxOnly) {
    Page page(300, 100, CanvasKind::Raster);
    const TextStyle style{.size = 20, .color = {0, 0, 0, 255}};
    const PixelBox measured = measureText("Gouraud 64", 20, 30, style);
    const PixelBox drawn = drawText(page, "Gouraud 64", 20, 30, style);
    const Image image = page.raster();
    EXPECT_EQ(drawn.x0, measured.x0);
    EXPECT_EQ(drawn.y1, measured.y1);
    EXPECT_EQ(drawn.width(), measured.width());
    EXPECT_GT(drawn.width(), 80);
    EXPECT_GE(drawn.height(), 14);
    EXPECT_NEAR(drawn.y0, 30, 2); // Start: the capitals' top at y
    const auto dark = [](Rgba8 p) { return p.r < 128; };
    EXPECT_GT(countPixels(image, drawn, dark), 100);
    const PixelBox grown{drawn.x0 - 2, drawn.y0 - 2, drawn.x1 + 2, drawn.y1 + 2};
    EXPECT_EQ(countPixels(image, {0, 0, image.width(), image.height()}, dark),
              countPixels(image, grown, dark));
    // Longer text, wider box; centred text is centred.
    EXPECT_GT(measureText("Gouraud 640", 0, 0, style).width(), drawn.width());
    TextStyle centred = style;
    centred.alignX = TextAlign::Center;
    const PixelBox c = measureText("Gouraud 64", 150, 50, centred);
    EXPECT_NEAR((c.x0 + c.x1) / 2.0, 150, 1.0);
    // Vertical text: taller than wide.
    TextStyle vertical = style;
    vertical.vertical = true;
    Page tallPage(60, 300, CanvasKind::Raster);
    const PixelBox v = drawText(tallPage, "Gouraud 64", 10, 250, vertical);
    const Image tall = tallPage.raster();
    EXPECT_GT(v.height(), v.width());
    EXPECT_GT(countPixels(tall, v, dark), 100);
    const PixelBox vGrown{v.x0 - 2, v.y0 - 2, v.x1 + 2, v.y1 + 2};
    EXPECT_EQ(countPixels(tall, {0, 0, tall.width(), tall.height()}, dark),
              countPixels(tall, vGrown, dark));
}

TEST(ChartText, TitleAndAxisLabelsDraw) {
    const std::vector<ChartSeries> data{series("flat", chartColor(0), {{1, 1, ""}, {10, 2, ""}})};
    ChartAxes plain;
    ChartAxes labelled = plain;
    labelled.title = "sphere: frame time against error";
    labelled.xLabel = "median frame time, ms";
    labelled.yLabel = "RMSE, 8-bit steps";
    const Image a = drawChart(plain, data), b = drawChart(labelled, data);
    const ChartLayout layout = layoutChart(labelled, data);
    const auto dark = [](Rgba8 p) { return p.r < 100 && p.g < 100 && p.b < 100; };
    const int titleWidth = static_cast<int>(layout.plotRight);
    EXPECT_EQ(countPixels(a, {0, 0, titleWidth, static_cast<int>(layout.plotTop) - 1}, dark), 0);
    EXPECT_GT(countPixels(b, {0, 0, titleWidth, static_cast<int>(layout.plotTop) - 1}, dark), 100);
    const PixelBox underXTicks{static_cast<int>(layout.plotLeft),
                               static_cast<int>(layout.plotBottom) + 30,
                               static_cast<int>(layout.plotRight), b.height()};
    EXPECT_GT(countPixels(b, underXTicks, dark), countPixels(a, underXTicks, dark) + 100);
    const PixelBox leftStrip{0, static_cast<int>(layout.plotTop), 30,
                             static_cast<int>(layout.plotBottom)};
    EXPECT_GT(countPixels(b, leftStrip, dark), 100);
}

// Light counts and subdivisions are ticked where they were measured (1, 2, 4, 8), not at round
// numbers between them (3, 5, 6, 7); the negative control: the same data without the option.
TEST(ChartLayoutTest, TicksAtTheDataWhereAsked) {
    const std::vector<ChartSeries> data{
        series("flat", chartColor(0), {{1, 5, ""}, {2, 6, ""}, {8, 9, ""}}),
        series("phong", chartColor(1), {{4, 7, ""}, {8, 10, ""}})};
    ChartAxes axes;
    axes.logX = false;
    axes.xTicksAtData = true;
    const ChartLayout layout = layoutChart(axes, data);
    EXPECT_EQ(layout.x.ticks, (std::vector<double>{1, 2, 4, 8}));
    EXPECT_EQ(layout.x.tickLabels, (std::vector<std::string>{"1", "2", "4", "8"}));
    EXPECT_TRUE(layout.x.minorTicks.empty());
    axes.xTicksAtData = false;
    const ChartLayout round = layoutChart(axes, data);
    EXPECT_NE(round.x.ticks, layout.x.ticks);
    // On a log axis too: the perspective chart's 1, 4, 16 quads per side.
    axes.logX = true;
    axes.xTicksAtData = true;
    const ChartLayout log =
        layoutChart(axes, {series("plane", chartColor(2), {{1, 3, ""}, {4, 2, ""}, {16, 1, ""}})});
    EXPECT_EQ(log.x.ticks, (std::vector<double>{1, 4, 16}));
}

// Two series with equal values (the perspective chart's gouraud and phong at screen-space
// interpolation): their markers are spread sideways, so both show; unequal points stay where
// the data puts them.
TEST(ChartLayoutTest, EqualPointsOfTwoSeriesAreSpreadApart) {
    const std::vector<ChartSeries> data{
        series("gouraud screen", chartColor(0), {{1, 5, ""}, {4, 3, ""}}),
        series("phong screen", chartColor(1), {{1, 5, ""}, {4, 2, ""}})};
    ChartAxes axes;
    const ChartLayout layout = layoutChart(axes, data);
    ASSERT_EQ(layout.markers.size(), 2u);
    const auto a = *layout.markers[0][0], b = *layout.markers[1][0];
    const auto data0 = *layout.toPixel(1, 5);
    EXPECT_GE(std::abs(a.first - b.first), 2 * layout.markerRadius)
        << "the markers still cover each other";
    EXPECT_DOUBLE_EQ(a.second, data0.second);
    EXPECT_NEAR((a.first + b.first) / 2, data0.first, 1e-9); // centred on the data
    // Points that differ are where the data is.
    EXPECT_EQ(*layout.markers[0][1], *layout.toPixel(4, 3));
    EXPECT_EQ(*layout.markers[1][1], *layout.toPixel(4, 2));
    // Drawn: both colours at their own markers.
    const Image image = drawChart(axes, data);
    EXPECT_EQ(pixelAt(image, a), chartColor(0));
    EXPECT_EQ(pixelAt(image, b), chartColor(1));
}

// A time's interquartile range: the range grows to hold it, and the bar is drawn through the
// marker from q1 to q3 (and not beyond).
TEST(ChartLayoutTest, SpreadsAreInTheRangeAndDrawnAsBars) {
    ChartPoint point{10, 5, ""};
    point.xLow = 2;
    point.xHigh = 50;
    const std::vector<ChartSeries> data{series("phong", chartColor(1), {point, {20, 8, ""}})};
    ChartAxes axes;
    const ChartLayout layout = layoutChart(axes, data);
    EXPECT_LT(layout.x.min, 2.0);
    EXPECT_GT(layout.x.max, 50.0);
    const Image image = drawChart(axes, data);
    const auto centre = *layout.toPixel(10, 5), low = *layout.toPixel(2, 5),
               high = *layout.toPixel(50, 5);
    const auto isBar = [&](Rgba8 p) { return channelDistance(p, kWhite) > 60; };
    for (double x : {low.first + 2, (low.first + centre.first) / 2, (centre.first + high.first) / 2,
                     high.first - 2})
        EXPECT_TRUE(isBar(pixelAt(image, {x, centre.second}))) << "no bar at x " << x;
    EXPECT_FALSE(isBar(pixelAt(image, {high.first + 8, centre.second})));
    // Without the spread nothing is drawn there (the negative control).
    const Image plain =
        drawChart(axes, {series("phong", chartColor(1), {{10, 5, ""}, {20, 8, ""}})});
    const ChartLayout plainLayout =
        layoutChart(axes, {series("phong", chartColor(1), {{10, 5, ""}, {20, 8, ""}})});
    const auto plainLow = *plainLayout.toPixel(12, 5);
    EXPECT_FALSE(isBar(pixelAt(plain, plainLow))) << "a bar without a spread";
}

TEST(ChartLayoutTest, TickLabelsDoNotOverlapOnANarrowChart) {
    ChartAxes axes;
    axes.width = 260;
    axes.height = 200;
    const std::vector<ChartSeries> data{series("s", chartColor(0), {{2, 1, ""}, {300, 2, ""}})};
    const ChartLayout layout = layoutChart(axes, data);
    ASSERT_GE(layout.x.ticks.size(), 5u); // 1-2-5 over 2.2 decades
    const TextStyle style{.size = 10};
    int shown = 0, lastEnd = -1000;
    for (std::size_t i = 0; i < layout.x.ticks.size(); ++i) {
        if (layout.x.tickLabels[i].empty()) continue;
        ++shown;
        const int centre = static_cast<int>(layout.toPixel(layout.x.ticks[i], layout.y.min)->first);
        const PixelBox box = measureText(layout.x.tickLabels[i], centre, 0,
                                         {.size = style.size, .alignX = TextAlign::Center});
        EXPECT_GT(box.x0, lastEnd) << layout.x.tickLabels[i];
        lastEnd = box.x1;
    }
    EXPECT_GE(shown, 2);
    EXPECT_LT(shown, static_cast<int>(layout.x.ticks.size())); // some were left out
    // On the default, wide chart every label has room.
    const ChartLayout wide = layoutChart(ChartAxes{}, data);
    for (const std::string& label : wide.x.tickLabels)
        EXPECT_FALSE(label.empty());
}

TEST(ChartDegenerate, EmptyInputGivesAnEmptyChart) {
    for (const std::vector<ChartSeries>& data :
         {std::vector<ChartSeries>{},
          std::vector<ChartSeries>{series("none", chartColor(0), {})}}) {
        const ChartLayout layout = layoutChart(ChartAxes{}, data);
        expectFiniteAxis(layout.x);
        expectFiniteAxis(layout.y);
        ASSERT_EQ(layout.notes.size(), 1u);
        EXPECT_EQ(layout.notes[0], "no data");
        EXPECT_EQ(drawChart(ChartAxes{}, data).width(), 1200);
    }
}

TEST(ChartDegenerate, SinglePointAndEqualValuesGetARange) {
    const Rgba8 colour = chartColor(2);
    for (bool logY : {false, true})
        for (const std::vector<ChartPoint>& points :
             {std::vector<ChartPoint>{{5, 3.2, "1"}},
              std::vector<ChartPoint>{{5, 3.2, "1"}, {5, 3.2, "2"}},
              std::vector<ChartPoint>{{7, 0.0, ""}, {9, 0.0, ""}}}) {
            ChartAxes axes;
            axes.logY = logY;
            const std::vector<ChartSeries> data{series("s", colour, points)};
            const ChartLayout layout = layoutChart(axes, data);
            expectFiniteAxis(layout.x);
            expectFiniteAxis(layout.y);
            const Image image = drawChart(axes, data);
            if (logY && points[0].y == 0.0) {
                EXPECT_FALSE(layout.toPixel(points[0].x, points[0].y));
                continue;
            }
            const auto pixel = layout.toPixel(points[0].x, points[0].y);
            ASSERT_TRUE(pixel);
            EXPECT_GT(pixel->first, layout.plotLeft);
            EXPECT_LT(pixel->first, layout.plotRight);
            EXPECT_GT(pixel->second, layout.plotTop);
            EXPECT_LT(pixel->second, layout.plotBottom);
            EXPECT_EQ(pixelAt(image, *pixel), colour);
        }
}

TEST(ChartDegenerate, ValuesALogAxisCannotShowAreLeftOutAndNoted) {
    const Rgba8 colour = chartColor(0);
    const double nan = std::nan(""), inf = INFINITY;
    const std::vector<ChartSeries> data{series("s", colour,
                                               {{0.0, 1, "zero"},
                                                {-3, 2, "negative"},
                                                {nan, 1, ""},
                                                {1, inf, ""},
                                                {2, 1, ""},
                                                {20, 5, ""},
                                                {4, -1, ""}})};
    ChartAxes axes;
    axes.logY = true;
    const ChartLayout layout = layoutChart(axes, data);
    expectFiniteAxis(layout.x);
    expectFiniteAxis(layout.y);
    const auto has = [&](const std::string& text) {
        return std::any_of(layout.notes.begin(), layout.notes.end(),
                           [&](const std::string& n) { return n.find(text) != std::string::npos; });
    };
    EXPECT_TRUE(has("2 points with x <= 0")) << ::testing::PrintToString(layout.notes);
    EXPECT_TRUE(has("1 point with y <= 0"));
    EXPECT_TRUE(has("2 points not finite"));
    // The range comes from the points that can be shown.
    EXPECT_LT(layout.x.min, 2.0);
    EXPECT_GT(layout.x.max, 20.0);
    EXPECT_LT(layout.x.max, 40.0);
    const Image image = drawChart(axes, data);
    EXPECT_EQ(pixelAt(image, *layout.toPixel(2, 1)), colour);
    EXPECT_EQ(pixelAt(image, *layout.toPixel(20, 5)), colour);
    // Everything invalid on both axes: no point at all, still a chart.
    const std::vector<ChartSeries> invalid{series("s", colour, {{0, 0, ""}, {-1, -1, ""}})};
    const ChartLayout empty = layoutChart(axes, invalid);
    expectFiniteAxis(empty.x);
    expectFiniteAxis(empty.y);
    EXPECT_NO_THROW(drawChart(axes, invalid));
}

// What shadelab guards before cairo sees it: coordinates that are not finite, or so far off
// that cairo's fixed-point numbers would overflow, draw nothing and leave the page usable.
TEST(ChartDegenerate, PrimitivesFarOffOrNotFiniteDrawNothing) {
    const Image blank = Page(50, 40, CanvasKind::Raster).raster();
    Page page(50, 40, CanvasKind::Raster);
    drawLine(page, -1e300, 5, -1e299, 1e300, 2.0, {0, 0, 0, 255});
    drawLine(page, std::nan(""), 5, 10, 10, 2.0, {0, 0, 0, 255});
    drawMarker(page, 1e300, -1e300, 5, MarkerShape::Triangle, {0, 0, 0, 255}, kWhite);
    drawMarker(page, INFINITY, 3, 5, MarkerShape::Circle, {0, 0, 0, 255}, std::nullopt);
    EXPECT_EQ(page.raster(), blank);
    // A line across the page from far outside still draws where it crosses.
    Page crossed(50, 40, CanvasKind::Raster);
    drawLine(crossed, -1e9, 20.5, 1e9, 20.5, 1.0, {0, 0, 0, 255});
    const Image image = crossed.raster();
    EXPECT_EQ(image.at(25, 20), (Rgba8{0, 0, 0, 255}));
    EXPECT_EQ(image.at(25, 18), kWhite);
}

// cairo's SVG of a chart: the page in pixels, as the PNG; every series in it, found by its colour
// (cairo writes text as glyph outlines, so names cannot be searched); the negative control: a
// colour no series has is not there.
std::string svgColour(Rgba8 c) {
    const auto percent = [](std::uint8_t v) {
        std::string text = fmt::format("{:.6f}", v / 2.55);
        while (text.back() == '0')
            text.pop_back(); // cairo writes 44.705882%, 100%
        if (text.back() == '.') text.pop_back();
        return text + "%";
    };
    return fmt::format("rgb({},{},{})", percent(c.r), percent(c.g), percent(c.b));
}

TEST(ChartSvg, EverySeriesIsInTheDocumentAtThePagesSize) {
    const std::vector<ChartSeries> data{
        series("flat", chartColor(0), {{1, 5, "8"}, {10, 3, "64"}}),
        series("phong", chartColor(2), {{2, 4, "8"}, {20, 1, "64"}})};
    ChartAxes axes;
    axes.width = 900;
    axes.height = 600;
    const std::string svg = drawChartSvg(axes, data);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find(R"(width="900px" height="600px" viewBox="0 0 900 600")"), std::string::npos)
        << svg.substr(0, 300);
    EXPECT_NE(svg.find(svgColour(chartColor(0))), std::string::npos) << svgColour(chartColor(0));
    EXPECT_NE(svg.find(svgColour(chartColor(2))), std::string::npos) << svgColour(chartColor(2));
    EXPECT_EQ(svg.find(svgColour(chartColor(5))), std::string::npos) << svgColour(chartColor(5));
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    // The same chart drawn again is the same document (bench --from redraws byte for byte).
    EXPECT_EQ(drawChartSvg(axes, data), svg);
}

// The chart module (libshadelab-cairo.so) across its boundary: it loads from the build, says
// which cairo it is, measures and draws in the font it is given, and a font it cannot read is an
// error in words, not a crash.
TEST(ChartModule, LoadsMeasuresDrawsAndRefusesAFontItCannotRead) {
    CanvasLibrary& library = canvasLibrary();
    EXPECT_EQ(library.version().rfind("1.", 0), 0u) << library.version();
    CanvasTextExtents h, hh;
    std::string error;
    ASSERT_TRUE(library.textExtents("H", 20, kChartFontFile, h, error)) << error;
    ASSERT_TRUE(library.textExtents("HH", 20, kChartFontFile, hh, error)) << error;
    EXPECT_LT(h.yBegin, -10); // the capital rises above the baseline
    EXPECT_GT(hh.xEnd - hh.xBegin, 1.8 * (h.xEnd - h.xBegin));
    EXPECT_FALSE(library.textExtents("H", 20, "/nonexistent/font.ttf", h, error));
    EXPECT_NE(error.find("/nonexistent/font.ttf"), std::string::npos) << error;
    EXPECT_EQ(library.create(40, 30, CanvasKind::Raster, "/nonexistent/font.ttf", error), nullptr);
    EXPECT_EQ(library.create(0, 30, CanvasKind::Raster, kChartFontFile, error), nullptr);
    // A red square on white, pixel for pixel where it was asked.
    Page page(40, 30, CanvasKind::Raster);
    fillBox(page, {10, 5, 20, 15}, {255, 0, 0, 255});
    const Image image = page.raster();
    EXPECT_EQ(image.at(10, 5), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(image.at(19, 14), (Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(image.at(20, 14), kWhite);
    EXPECT_EQ(image.at(9, 5), kWhite);
}

TEST(ChartDegenerate, TooSmallACanvasIsAnError) {
    ChartAxes axes;
    axes.width = 100;
    axes.height = 80;
    EXPECT_THROW(drawChart(axes, {}), Error);
}

TEST(ChartPalette, ColoursAreDistinct) {
    for (std::size_t i = 0; i < 8; ++i)
        for (std::size_t j = i + 1; j < 8; ++j)
            EXPECT_GT(channelDistance(chartColor(i), chartColor(j)), 40);
    EXPECT_EQ(chartColor(0), chartColor(8));
}

} // namespace
} // namespace shadelab::plot
