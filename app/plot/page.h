#pragma once
// The drawing primitives (text, lines, boxes, markers, images) on a Page, that the chart
// (plot/chart.h) and the bench's contact sheet share.
//
// Drawn by cairo (the chart module, plot/canvas.h) with one font file, kChartFontFile; every
// function that draws text throws shadelab::Error naming the file and its Debian package if it
// is missing.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"
#include "plot/canvas.h"

namespace shadelab::plot {

inline constexpr const char* kChartFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kChartFontPackage = "fonts-dejavu-core";
inline constexpr Rgba8 kWhite{255, 255, 255, 255}; // a page's paper, a label's halo

// A page to draw on, white: a raster (for a PNG) or an SVG document, drawn by cairo in the
// chart module (plot/canvas.h). Throws Error if the font or the module is missing.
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
// The capitals' height and the descenders' depth at a size, so that every line of a size
// aligns alike whatever letters it has.
std::pair<double, double> fontMetrics(int size);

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

} // namespace shadelab::plot
