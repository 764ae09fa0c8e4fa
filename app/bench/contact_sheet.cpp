#include "bench/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include "compare/image_compare.h"
#include "core/error.h"
#include "core/image_io.h"

namespace shadelab::bench {
// The page, charts and colours of plot/.
using namespace plot;
namespace {

constexpr Rgba8 kWhite{255, 255, 255, 255};
constexpr Rgba8 kTextColor{33, 33, 33, 255};
constexpr Rgba8 kCaptionColor{70, 70, 70, 255};
constexpr Rgba8 kSlotBorder{200, 200, 200, 255};

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> result;
    if (text.empty()) return result;
    std::size_t start = 0;
    for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
        result.push_back(text.substr(start, end - start));
    result.push_back(text.substr(start));
    return result;
}

int lineHeight(int size) { return measureText("H", 0, 0, {.size = size}).height(); }
int textWidth(const std::string& text, int size) {
    return measureText(text, 0, 0, {.size = size}).width();
}

// The sheet's measures, from the slot size.
struct SheetFonts {
    int base, title, small, margin, gap, innerGap, columnGap, rowGap;
};

SheetFonts sheetFonts(int slotWidth) {
    const int base = std::clamp(static_cast<int>(std::lround(slotWidth / 18.0)), 11, 18);
    return {base,
            static_cast<int>(std::lround(base * 1.35)),
            std::max(9, static_cast<int>(std::lround(base * 0.85))),
            base,
            std::max(3, base / 2),
            std::max(2, base / 4),
            base,
            static_cast<int>(std::lround(base * 0.8))};
}

std::pair<int, int> slotSize(const ContactSheet& sheet) {
    if (sheet.slotWidth > 0 && sheet.slotHeight > 0) return {sheet.slotWidth, sheet.slotHeight};
    int widest = 0, tallest = 0;
    for (const auto& row : sheet.cells)
        for (const ContactCell& cell : row)
            for (const Image& image : cell.images) {
                widest = std::max(widest, image.width());
                tallest = std::max(tallest, image.height());
            }
    if (widest == 0 || tallest == 0) return {160, 120};
    const int cap = std::max(16, sheet.maxSlotWidth);
    if (widest <= cap) return {widest, tallest};
    return {cap, std::max(1, static_cast<int>(
                                 std::lround(static_cast<double>(tallest) * cap / widest)))};
}

// The largest size of `width` x `height`'s aspect that fits the slot.
std::pair<int, int> fittedSize(int width, int height, int slotWidth, int slotHeight) {
    const double scale =
        std::min(static_cast<double>(slotWidth) / width, static_cast<double>(slotHeight) / height);
    return {std::clamp(static_cast<int>(std::lround(width * scale)), 1, slotWidth),
            std::clamp(static_cast<int>(std::lround(height * scale)), 1, slotHeight)};
}

// Everything layoutContactSheet works out, a little more than it tells.
struct SheetGeometry {
    ContactSheetLayout layout;
    SheetFonts fonts{};
    int titleTop = 0, headerTop = 0, labelsTop = 0, keyTop = 0;
    int gridLeft = 0, gridTop = 0, columnWidth = 0, cellHeight = 0, cellImagesWidth = 0;
    std::size_t captionLines = 0;
};

// Rows, columns and images per cell: the headers' and the cells' most; the most caption lines.
void countGrid(const ContactSheet& sheet, SheetGeometry& g) {
    ContactSheetLayout& layout = g.layout;
    layout.rows = std::max(sheet.rowHeaders.size(), sheet.cells.size());
    layout.columns = sheet.columnHeaders.size();
    layout.imagesPerCell = std::max<std::size_t>(1, sheet.imageLabels.size());
    for (const auto& row : sheet.cells) {
        layout.columns = std::max(layout.columns, row.size());
        for (const ContactCell& cell : row) {
            layout.imagesPerCell = std::max(layout.imagesPerCell, cell.images.size());
            g.captionLines = std::max(g.captionLines, lines(cell.caption).size());
        }
    }
}

// A column as wide as its images, its header and its widest caption line; returns the row
// headers' width (with their gaps).
int measureColumns(const ContactSheet& sheet, SheetGeometry& g) {
    const ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    g.cellImagesWidth = static_cast<int>(layout.imagesPerCell) * layout.slotWidth +
                        static_cast<int>(layout.imagesPerCell - 1) * f.innerGap;
    g.columnWidth = g.cellImagesWidth;
    for (const std::string& header : sheet.columnHeaders)
        g.columnWidth = std::max(g.columnWidth, textWidth(header, f.base));
    for (const auto& row : sheet.cells)
        for (const ContactCell& cell : row)
            for (const std::string& line : lines(cell.caption))
                g.columnWidth = std::max(g.columnWidth, textWidth(line, f.small));
    int rowHeaderWidth = 0;
    for (const std::string& header : sheet.rowHeaders)
        rowHeaderWidth = std::max(rowHeaderWidth, textWidth(header, f.base));
    if (rowHeaderWidth) rowHeaderWidth += 2 * f.gap;
    return rowHeaderWidth;
}

// Top to bottom: the title, the column headers, the image labels, the grid, the key; the
// sheet's height.
void placeDown(const ContactSheet& sheet, SheetGeometry& g) {
    ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    const int captionLineHeight = lineHeight(f.small) + f.innerGap;
    g.cellHeight =
        layout.slotHeight +
        (g.captionLines ? f.gap + static_cast<int>(g.captionLines) * captionLineHeight : 0);
    int y = f.margin;
    g.titleTop = y;
    if (!sheet.title.empty()) y += lineHeight(f.title) + 2 * f.gap;
    g.headerTop = y;
    if (!sheet.columnHeaders.empty()) y += lineHeight(f.base) + f.gap;
    g.labelsTop = y;
    if (!sheet.imageLabels.empty()) y += lineHeight(f.small) + f.gap;
    g.gridTop = y;
    const auto rows = static_cast<int>(layout.rows);
    y += rows * g.cellHeight + std::max(0, rows - 1) * f.rowGap;
    g.keyTop = y + f.gap * 2;
    const bool hasKey = !sheet.key.empty() || !sheet.keyTitle.empty();
    if (hasKey) y = g.keyTop + lineHeight(f.small);
    layout.height = y + f.margin;
}

// The widest of the grid, the title and the key (at least 200 pixels).
int sheetWidth(const ContactSheet& sheet, const SheetGeometry& g) {
    const SheetFonts& f = g.fonts;
    const auto columns = static_cast<int>(g.layout.columns);
    int keyWidth = textWidth(sheet.keyTitle, f.small);
    for (const ColorKeyEntry& entry : sheet.key)
        keyWidth += 3 * f.gap + lineHeight(f.small) + textWidth(entry.text, f.small);
    return std::max(
        {g.gridLeft + columns * g.columnWidth + std::max(0, columns - 1) * f.columnGap + f.margin,
         2 * f.margin + textWidth(sheet.title, f.title), 2 * f.margin + keyWidth, 200});
}

// Each image's slot, row by row, column by column, image by image; a cell's images centred in
// its column.
void placeSlots(SheetGeometry& g) {
    ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    for (std::size_t row = 0; row < layout.rows; ++row)
        for (std::size_t column = 0; column < layout.columns; ++column) {
            const int cellLeft = g.gridLeft +
                                 static_cast<int>(column) * (g.columnWidth + f.columnGap) +
                                 (g.columnWidth - g.cellImagesWidth) / 2;
            const int cellTop = g.gridTop + static_cast<int>(row) * (g.cellHeight + f.rowGap);
            for (std::size_t image = 0; image < layout.imagesPerCell; ++image) {
                const int left =
                    cellLeft + static_cast<int>(image) * (layout.slotWidth + f.innerGap);
                layout.slots.push_back(
                    {left, cellTop, left + layout.slotWidth, cellTop + layout.slotHeight});
            }
        }
}

SheetGeometry sheetGeometry(const ContactSheet& sheet) {
    SheetGeometry g;
    ContactSheetLayout& layout = g.layout;
    std::tie(layout.slotWidth, layout.slotHeight) = slotSize(sheet);
    g.fonts = sheetFonts(layout.slotWidth);
    countGrid(sheet, g);
    const int rowHeaderWidth = measureColumns(sheet, g);
    placeDown(sheet, g);
    g.gridLeft = g.fonts.margin + rowHeaderWidth;
    layout.width = sheetWidth(sheet, g);
    if (static_cast<long long>(layout.width) * layout.height > (1LL << 28))
        throw Error("contact sheet: {}x{} pixels is too large", layout.width, layout.height);
    placeSlots(g);
    return g;
}

} // namespace

ContactSheetLayout layoutContactSheet(const ContactSheet& sheet) {
    return sheetGeometry(sheet).layout;
}

namespace {

// Over each column of the first row: its header and its images' labels.
void drawColumnHeaders(Page& out, const ContactSheet& sheet, const SheetGeometry& g) {
    const ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    for (std::size_t column = 0; column < layout.columns; ++column) {
        const PixelBox& first = layout.slot(0, column, 0);
        const PixelBox& last = layout.slot(0, column, layout.imagesPerCell - 1);
        if (column < sheet.columnHeaders.size())
            drawText(out, sheet.columnHeaders[column], (first.x0 + last.x1) / 2, g.headerTop,
                     {.size = f.base, .color = kTextColor, .alignX = TextAlign::Center});
        for (std::size_t image = 0; image < sheet.imageLabels.size(); ++image) {
            const PixelBox& slot = layout.slot(0, column, image);
            drawText(out, sheet.imageLabels[image], (slot.x0 + slot.x1) / 2, g.labelsTop,
                     {.size = f.small, .color = kCaptionColor, .alignX = TextAlign::Center});
        }
    }
}

// A cell's slots (background and border, each image fitted and centred) and its caption; a
// missing cell (null) leaves its slots blank.
void drawCell(Page& out, const ContactSheet& sheet, const SheetGeometry& g, std::size_t row,
              std::size_t column, const ContactCell* cell) {
    const ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    for (std::size_t i = 0; i < layout.imagesPerCell; ++i) {
        const PixelBox& slot = layout.slot(row, column, i);
        fillBox(out, slot, sheet.slotBackground);
        outlineBox(out, {slot.x0 - 1, slot.y0 - 1, slot.x1 + 1, slot.y1 + 1}, kSlotBorder);
        if (!cell || i >= cell->images.size() || cell->images[i].empty()) continue;
        const Image& image = cell->images[i];
        const auto [w, h] =
            fittedSize(image.width(), image.height(), layout.slotWidth, layout.slotHeight);
        // Over the slot's background, which shows through transparent pixels.
        drawImage(out, image, slot.x0 + (layout.slotWidth - w) / 2,
                  slot.y0 + (layout.slotHeight - h) / 2, w, h);
    }
    if (!cell) return;
    const PixelBox& first = layout.slot(row, column, 0);
    const PixelBox& last = layout.slot(row, column, layout.imagesPerCell - 1);
    int y = first.y1 + f.gap;
    for (const std::string& line : lines(cell->caption)) {
        drawText(out, line, (first.x0 + last.x1) / 2, y,
                 {.size = f.small, .color = kCaptionColor, .alignX = TextAlign::Center});
        y += lineHeight(f.small) + f.innerGap;
    }
}

// Each row: its header, then its cells.
void drawRows(Page& out, const ContactSheet& sheet, const SheetGeometry& g) {
    const ContactSheetLayout& layout = g.layout;
    const SheetFonts& f = g.fonts;
    for (std::size_t row = 0; row < layout.rows; ++row) {
        const PixelBox& rowFirst = layout.slot(row, 0, 0);
        if (row < sheet.rowHeaders.size())
            drawText(out, sheet.rowHeaders[row], f.margin, (rowFirst.y0 + rowFirst.y1) / 2,
                     {.size = f.base, .color = kTextColor, .alignY = TextAlign::Center});
        for (std::size_t column = 0; column < layout.columns; ++column) {
            const ContactCell* cell = row < sheet.cells.size() && column < sheet.cells[row].size()
                                          ? &sheet.cells[row][column]
                                          : nullptr;
            drawCell(out, sheet, g, row, column, cell);
        }
    }
}

// The key's title, then a swatch and its text for each entry, in one line.
void drawKey(Page& out, const ContactSheet& sheet, const SheetGeometry& g) {
    const SheetFonts& f = g.fonts;
    int x = f.margin;
    if (!sheet.keyTitle.empty())
        x = drawText(out, sheet.keyTitle, x, g.keyTop, {.size = f.small, .color = kTextColor}).x1 +
            f.gap;
    for (const ColorKeyEntry& entry : sheet.key) {
        const int side = lineHeight(f.small);
        x += f.gap;
        fillBox(out, {x, g.keyTop, x + side, g.keyTop + side}, entry.color);
        outlineBox(out, {x, g.keyTop, x + side, g.keyTop + side}, kSlotBorder);
        x = drawText(out, entry.text, x + side + f.gap, g.keyTop,
                     {.size = f.small, .color = kTextColor})
                .x1 +
            f.gap;
    }
}

} // namespace

Image drawContactSheet(const ContactSheet& sheet) {
    const SheetGeometry g = sheetGeometry(sheet);
    const ContactSheetLayout& layout = g.layout;
    Page out(layout.width, layout.height, CanvasKind::Raster);
    if (!sheet.title.empty())
        drawText(out, sheet.title, g.fonts.margin, g.titleTop,
                 {.size = g.fonts.title, .color = kTextColor});
    if (layout.rows == 0 || layout.columns == 0)
        return out.raster(); // headers need a row to sit over
    drawColumnHeaders(out, sheet, g);
    drawRows(out, sheet, g);
    drawKey(out, sheet, g);
    return out.raster();
}

std::vector<ColorKeyEntry> heatmapKey() {
    // One pixel pair per band; the heatmap colours the difference.
    const Rgba8 grey{128, 128, 128, 255}, background{0, 0, 0, 0};
    const auto colourOf = [&](Rgba8 a, Rgba8 b) {
        return differenceHeatmap(Image(1, 1, a), Image(1, 1, b), background).at(0, 0);
    };
    const auto plus = [&](int steps) {
        const auto v = static_cast<std::uint8_t>(grey.r + steps);
        return Rgba8{v, grey.g, grey.b, grey.a};
    };
    return {{colourOf(grey, plus(1)), "1 step"},
            {colourOf(grey, plus(2)), "2-3 steps"},
            {colourOf(grey, plus(4)), "4-15 steps"},
            {colourOf(grey, plus(16)), "16+ steps"},
            {colourOf(background, grey), "drawn in one only"}};
}

} // namespace shadelab::bench
