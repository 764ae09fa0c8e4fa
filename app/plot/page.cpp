#include "plot/page.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/error.h"

namespace shadelab::plot {
namespace {

// ---- text --------------------------------------------------------------------------------

const char* fontFile() {
    // Checked until found once: the font can appear (be installed) while a program runs.
    static std::atomic<bool> found{false};
    if (!found) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(kChartFontFile, ec))
            throw Error("{}: font not found; install the Debian package {}", kChartFontFile,
                        kChartFontPackage);
        found = true;
    }
    return kChartFontFile;
}

// A line's ink relative to the left end of its baseline (y down), as cairo draws it.
CanvasTextExtents textSize(const std::string& text, int size) {
    CanvasTextExtents extents;
    std::string error;
    if (!canvasLibrary().textExtents(text, size, fontFile(), extents, error))
        throw Error("{}: cannot measure text: {}", kChartFontFile, error);
    return extents;
}
double alignedAt(TextAlign align, double start, double end) {
    switch (align) {
    case TextAlign::Start:
        return start;
    case TextAlign::Center:
        return 0.5 * (start + end);
    case TextAlign::End:
        return end;
    }
    return start;
}

// Where a line of text goes: the box that counts as its (ink width by the font's line height,
// plus the halo, on the page) and the left end of its baseline, before any turn.
struct TextPlacement {
    double originX = 0, originY = 0;
    PixelBox box;
};

constexpr double kHaloWidth = 2.0;

TextPlacement placeText(const std::string& text, int x, int y, const TextStyle& style) {
    const auto [capHeight, descent] = fontMetrics(style.size);
    const CanvasTextExtents ink = text.empty() ? CanvasTextExtents{} : textSize(text, style.size);
    const double pad = style.halo ? kHaloWidth + 1.0 : 1.0;
    // The line box about the baseline's left end, unturned: u along the text, v down.
    const double u0 = ink.xBegin - pad, u1 = ink.xEnd + pad, v0 = -capHeight - pad,
                 v1 = descent + pad;
    // On the page: unturned as it is; a quarter counter-clockwise takes (u, v) to (v, -u).
    const double left = style.vertical ? v0 : u0, right = style.vertical ? v1 : u1;
    const double top = style.vertical ? -u1 : v0, bottom = style.vertical ? -u0 : v1;
    const double dx = x - alignedAt(style.alignX, left, right),
                 dy = y - alignedAt(style.alignY, top, bottom);
    TextPlacement placement;
    placement.originX = dx;
    placement.originY = dy;
    placement.box = {
        static_cast<int>(std::floor(left + dx)), static_cast<int>(std::floor(top + dy)),
        static_cast<int>(std::ceil(right + dx)), static_cast<int>(std::ceil(bottom + dy))};
    return placement;
}

// A marker's outline as a polygon about its centre (y down); a circle is drawn as a circle.
std::vector<double> markerPolygon(MarkerShape shape, double x, double y, double radius) {
    switch (shape) {
    case MarkerShape::Square: {
        const double h = radius * 0.86;
        return {x - h, y - h, x + h, y - h, x + h, y + h, x - h, y + h};
    }
    case MarkerShape::Diamond: {
        const double h = radius * 1.25;
        return {x, y - h, x + h, y, x, y + h, x - h, y};
    }
    case MarkerShape::Triangle: {
        // Equilateral, pointing up, its centroid at the centre.
        const double inradius = radius * 0.62, circumradius = 2.0 * inradius;
        const double halfSide = circumradius * 0.8660254;
        return {x, y - circumradius, x + halfSide, y + inradius, x - halfSide, y + inradius};
    }
    case MarkerShape::Circle:
        break;
    }
    return {};
}

} // namespace

// Kept: measured once a size.
std::pair<double, double> fontMetrics(int size) {
    static std::mutex mutex;
    static std::map<int, std::pair<double, double>> known;
    const std::lock_guard lock(mutex);
    const auto found = known.find(size);
    if (found != known.end()) return found->second;
    return known[size] = {-textSize("H", size).yBegin, textSize("g", size).yEnd};
}

bool PixelBox::overlaps(const PixelBox& other) const {
    return x0 < other.x1 && other.x0 < x1 && y0 < other.y1 && other.y0 < y1;
}

PixelBox measureText(const std::string& text, int x, int y, const TextStyle& style) {
    if (text.empty()) return {x, y, x, y};
    return placeText(text, x, y, style).box;
}

PixelBox drawText(Page& page, const std::string& text, int x, int y, const TextStyle& style) {
    if (text.empty()) return {x, y, x, y};
    const TextPlacement placement = placeText(text, x, y, style);
    page.canvas().text(text, placement.originX, placement.originY, style.size, style.color,
                       style.vertical, style.halo ? kHaloWidth : 0.0, style.halo.value_or(kWhite));
    return placement.box;
}

void fillBox(Page& page, const PixelBox& box, Rgba8 color) {
    if (box.width() <= 0 || box.height() <= 0) return;
    page.canvas().fillRectangle(box.x0, box.y0, box.x1, box.y1, color);
}

void outlineBox(Page& page, const PixelBox& box, Rgba8 color) {
    if (box.width() <= 0 || box.height() <= 0) return;
    fillBox(page, {box.x0, box.y0, box.x1, box.y0 + 1}, color);
    fillBox(page, {box.x0, box.y1 - 1, box.x1, box.y1}, color);
    fillBox(page, {box.x0, box.y0 + 1, box.x0 + 1, box.y1 - 1}, color);
    fillBox(page, {box.x1 - 1, box.y0 + 1, box.x1, box.y1 - 1}, color);
}

void drawLine(Page& page, double x0, double y0, double x1, double y1, double width, Rgba8 color,
              const std::vector<double>& dashes) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1) ||
        !(width > 0.0))
        return;
    // Clipped to the page and a margin (Liang-Barsky) first: cairo's 24.8 fixed-point numbers
    // would overflow on a far-off end and draw the line elsewhere.
    const double margin = width + 16.0;
    const double dx = x1 - x0, dy = y1 - y0;
    double t0 = 0.0, t1 = 1.0;
    const auto clip = [&](double p, double q) { // keeps t with p * t <= q
        if (p == 0.0) return q >= 0.0;
        const double t = q / p;
        if (p < 0.0)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
        return t0 <= t1;
    };
    if (!clip(-dx, x0 + margin) || !clip(dx, page.width() + margin - x0) ||
        !clip(-dy, y0 + margin) || !clip(dy, page.height() + margin - y0))
        return;
    page.canvas().line(x0 + t0 * dx, y0 + t0 * dy, x0 + t1 * dx, y0 + t1 * dy, width, color,
                       dashes);
}

void drawMarker(Page& page, double x, double y, double radius, MarkerShape shape, Rgba8 fill,
                std::optional<Rgba8> outline) {
    if (!std::isfinite(x) || !std::isfinite(y) || !(radius > 0.0)) return;
    const double reach = 2.0 * radius + 4.0; // wholly off the page: nothing to draw
    if (x < -reach || y < -reach || x > page.width() + reach || y > page.height() + reach) return;
    // The rim: a 3-pixel stroke centred on the edge, whose inner half the fill then covers, so
    // 1.5 pixels show outside the shape.
    const Rgba8 rim = outline.value_or(fill);
    const double rimWidth = outline ? 3.0 : 0.0;
    if (shape == MarkerShape::Circle) {
        if (outline) page.canvas().circle(x, y, radius, rim, rim, rimWidth);
        page.canvas().circle(x, y, radius, fill, fill, 0.0);
    } else {
        const std::vector<double> polygon = markerPolygon(shape, x, y, radius);
        if (outline) page.canvas().polygon(polygon, rim, rim, rimWidth);
        page.canvas().polygon(polygon, fill, fill, 0.0);
    }
}

void drawImage(Page& page, const Image& image, double x, double y, double width, double height) {
    if (image.width() == 0 || image.height() == 0) return;
    page.canvas().image(image.data(), image.width(), image.height(), x, y, width, height);
}

Page::Page(int width, int height, CanvasKind kind) : width_(width), height_(height), kind_(kind) {
    std::string error;
    canvas_ = canvasLibrary().create(width, height, kind, fontFile(), error);
    if (!canvas_) throw Error("chart: {}", error);
}

Page::~Page() = default;

Image Page::raster() {
    std::vector<std::uint8_t> pixels;
    std::string svg, error;
    if (kind_ != CanvasKind::Raster || !canvas_->finish(pixels, svg, error))
        throw Error("chart: {}", error.empty() ? "not a raster page" : error);
    Image image(width_, height_);
    std::memcpy(image.data(), pixels.data(), pixels.size());
    return image;
}

std::string Page::svg() {
    std::vector<std::uint8_t> pixels;
    std::string svg, error;
    if (kind_ != CanvasKind::Svg || !canvas_->finish(pixels, svg, error))
        throw Error("chart: {}", error.empty() ? "not an SVG page" : error);
    return svg;
}

} // namespace shadelab::plot
