#pragma once
// What only cairo does for shadelab: drawing the bench's charts and contact sheet, antialiased,
// to a raster (a PNG) or to an SVG document, behind one interface that libshadelab-cairo.so
// implements. The module is opened by bench's first chart (and by info, for cairo's version):
// render and --help never load cairo, fontconfig, freetype and pixman. Plain types cross the
// boundary; errors come back as text (no exception crosses it), as in core/image_library.h.
//
// Coordinates are pixels of the page: x right, y down, (0, 0) the top-left corner.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h" // Rgba8 only: the module links nothing of shadelab

namespace shadelab::plot {

enum class CanvasKind { Raster, Svg };

// A line of text at a size, relative to the left end of its baseline (y down): cairo's ink
// extents.
struct CanvasTextExtents {
    double xBegin = 0, xEnd = 0, yBegin = 0, yEnd = 0;
};

class Canvas {
public:
    virtual ~Canvas() = default;

    // A straight line of `width` pixels with butt ends; `dashes`: on and off lengths in pixels,
    // repeating (empty: solid).
    virtual void line(double x0, double y0, double x1, double y1, double width, Rgba8 color,
                      const std::vector<double>& dashes) = 0;
    virtual void fillRectangle(double x0, double y0, double x1, double y1, Rgba8 color) = 0;
    // A closed polygon (x, y pairs) or a circle, filled, with an outline of `outlineWidth`
    // pixels centred on its edge (0: none).
    virtual void polygon(const std::vector<double>& xy, Rgba8 fill, Rgba8 outline,
                         double outlineWidth) = 0;
    virtual void circle(double x, double y, double radius, Rgba8 fill, Rgba8 outline,
                        double outlineWidth) = 0;
    // One line of text in the canvas's font at `size` pixels, the left end of its baseline at
    // (x, y); `vertical`: turned a quarter counter-clockwise about that point (reads bottom to
    // top). `haloWidth` > 0: first an outline of that width in `halo`, for text over lines.
    virtual void text(const std::string& text, double x, double y, double size, Rgba8 color,
                      bool vertical, double haloWidth, Rgba8 halo) = 0;
    // An RGBA8 image (rows top to bottom, alpha unassociated) scaled into the rectangle at (x, y)
    // of drawWidth x drawHeight pixels: filtered down, nearest up.
    virtual void image(const std::uint8_t* rgba, int width, int height, double x, double y,
                       double drawWidth, double drawHeight) = 0;

    // Ends the drawing. Raster: width * height RGBA8 pixels into `pixels`; Svg: the document
    // into `svg`. False with `error` set on failure.
    virtual bool finish(std::vector<std::uint8_t>& pixels, std::string& svg,
                        std::string& error) = 0;
};

class CanvasLibrary {
public:
    virtual ~CanvasLibrary() = default;
    virtual std::string version() const = 0; // cairo's, "1.16.0"
    // A white page; text in the TrueType font file `fontFile`. Null with `error` set.
    virtual std::unique_ptr<Canvas> create(int width, int height, CanvasKind kind,
                                           const char* fontFile, std::string& error) = 0;
    virtual bool textExtents(const std::string& text, double size, const char* fontFile,
                             CanvasTextExtents& out, std::string& error) = 0;
};

// The module's one entry point; its name carries the interface's version.
#define SHADELAB_CANVAS_LIBRARY_ENTRY shadelab_canvas_library_v1
#define SHADELAB_CANVAS_LIBRARY_NAME "shadelab_canvas_library_v1"
extern "C" CanvasLibrary* SHADELAB_CANVAS_LIBRARY_ENTRY();

// The canvas library, the module loaded on first call (thread-safe). Throws Error naming the
// module and why it cannot be loaded.
CanvasLibrary& canvasLibrary();

} // namespace shadelab::plot
