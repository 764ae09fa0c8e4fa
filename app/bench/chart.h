#pragma once
// A scatter / line chart drawn into an Image: the bench's Pareto chart (time against error,
// one series per shading mode, each point labelled by its tessellation), but nothing in it
// knows about shading. Also the drawing primitives (text, lines, boxes, markers) that the
// contact sheet shares.
//
// Drawn by cairo (the chart module, bench/canvas.h) with one font file, kChartFontFile; every
// function that draws text throws shadelab::Error naming the file and its Debian package if it
// is missing.
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/canvas.h"
#include "core/image.h"

namespace shadelab::bench {

// ---- the chart ------------------------------------------------------------------------------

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
// the size is too small or the font or the chart module (bench/canvas.h) is missing.
Image drawChart(const ChartAxes& axes, const std::vector<ChartSeries>& series);
std::string drawChartSvg(const ChartAxes& axes, const std::vector<ChartSeries>& series);

// Tick values. Linear: multiples of 1, 2 or 5 x 10^k, about `targetCount` of them inside
// [min, max]. Log (0 < min): 1-2-5 in each decade for up to 2.5 decades, decades up to 12, then
// every n-th decade; a range too narrow for two such values gets linear ticks.
std::vector<double> linearTicks(double min, double max, int targetCount = 6);
std::vector<double> logTicks(double min, double max);

// Distinguishable colours (Okabe and Ito's colour-blind-safe set), repeating after 8.
Rgba8 chartColor(std::size_t index);

// ---- drawing primitives (shared with the contact sheet) ---------------------------------

inline constexpr const char* kChartFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kChartFontPackage = "fonts-dejavu-core";

// A page to draw on, white: a raster (for a PNG) or an SVG document, drawn by cairo in the
// chart module (bench/canvas.h). Throws Error if the font or the module is missing.
class Page {
public:
    Page(int width, int height, CanvasKind kind);
    ~Page();
    int width() const { return width_; }
    int height() const { return height_; }
    Canvas& canvas() { return *canvas_; }
    // The drawing, once: a raster page's pixels, an SVG page's document.
    Image raster();
    std::string svg();

private:
    int width_, height_;
    CanvasKind kind_;
    std::unique_ptr<Canvas> canvas_;
};

// A rectangle in pixels: x0 <= x < x1, y0 <= y < y1.
struct PixelBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool overlaps(const PixelBox& other) const;
};

enum class TextAlign { Start, Center, End };

struct TextStyle {
    int size = 16; // the font's size in pixels
    Rgba8 color{0, 0, 0, 255};
    // Horizontal anchor; vertical: Start = top of the capitals, Center = middle of the
    // capitals, End = bottom of the descenders. For vertical text both refer to the page.
    TextAlign alignX = TextAlign::Start, alignY = TextAlign::Start;
    bool vertical = false;       // reads bottom to top (a y-axis label)
    std::optional<Rgba8> halo{}; // a 2-pixel outline in this colour, for text over lines
};

// One line of text (no '\n'). The box it would cover when drawn at (x, y); empty text gives an
// empty box at (x, y).
PixelBox measureText(const std::string& text, int x, int y, const TextStyle& style);
// Draws and returns the box it covers.
PixelBox drawText(Page& page, const std::string& text, int x, int y, const TextStyle& style);

// Fills the pixels of `box`, blending a translucent colour.
void fillBox(Page& page, const PixelBox& box, Rgba8 color);
// A one-pixel outline just inside `box`.
void outlineBox(Page& page, const PixelBox& box, Rgba8 color);
// An antialiased line of `width` pixels between two points in pixel coordinates; `dashes`: on
// and off lengths (empty: solid).
void drawLine(Page& page, double x0, double y0, double x1, double y1, double width, Rgba8 color,
              const std::vector<double>& dashes = {});

enum class MarkerShape { Circle, Square, Diamond, Triangle };
// A filled marker centred on (x, y), `radius` pixels, with an `outline`-coloured rim.
void drawMarker(Page& page, double x, double y, double radius, MarkerShape shape, Rgba8 fill,
                std::optional<Rgba8> outline);
// `image` scaled into the rectangle at (x, y) of width x height pixels (filtered down, nearest up).
void drawImage(Page& page, const Image& image, double x, double y, double width, double height);

} // namespace shadelab::bench
