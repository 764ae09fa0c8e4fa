#pragma once
// A contact sheet: a grid of labelled cells (rows e.g. shading modes, columns e.g.
// tessellations), each cell one or more images side by side (e.g. a render and its error
// heatmap) and a caption (e.g. "RMSE 3.2"). Images of any size are scaled, aspect kept, into
// one common slot size. Text as in plot/page.h (throws Error if the font is missing).
#include <cstddef>
#include <string>
#include <vector>

#include "core/image.h"
#include "plot/page.h"

namespace shadelab::bench {

using plot::PixelBox;

struct ContactCell {
    std::vector<Image> images; // side by side; an empty Image leaves its slot blank
    std::string caption;       // under the images; '\n' separates lines
};

// A colour swatch and its meaning, in a line under the grid.
struct ColorKeyEntry {
    Rgba8 color;
    std::string text;
};

struct ContactSheet {
    std::string title;
    std::vector<std::string> rowHeaders;    // left of each row
    std::vector<std::string> columnHeaders; // above each column
    std::vector<std::string> imageLabels; // above each slot of every column, e.g. "render", "error"
    std::vector<std::vector<ContactCell>> cells; // [row][column]; missing cells stay blank
    std::string keyTitle;                        // in front of the key, e.g. "error heatmap:"
    std::vector<ColorKeyEntry> key;
    // Each image's slot. 0: the largest image's size, scaled down to at most maxSlotWidth wide.
    int slotWidth = 0, slotHeight = 0;
    int maxSlotWidth = 320;
    // Behind images with transparency (renders cleared to alpha 0) and in blank slots.
    Rgba8 slotBackground{48, 48, 48, 255};
};

// Where drawContactSheet puts things.
struct ContactSheetLayout {
    int width = 0, height = 0;
    int slotWidth = 0, slotHeight = 0;
    std::size_t rows = 0, columns = 0, imagesPerCell = 0;
    std::vector<PixelBox> slots; // row by row, column by column, image by image

    const PixelBox& slot(std::size_t row, std::size_t column, std::size_t image) const {
        return slots[(row * columns + column) * imagesPerCell + image];
    }
};

ContactSheetLayout layoutContactSheet(const ContactSheet& sheet);

// On white. Each image is scaled to the largest size with its aspect ratio that fits its slot
// (OpenImageIO's resize: Lanczos down, box up), centred, over slotBackground.
Image drawContactSheet(const ContactSheet& sheet);

// The colours of compare/image_compare.h's differenceHeatmap and what they mean, read from
// the heatmap itself (so the key cannot drift from it).
std::vector<ColorKeyEntry> heatmapKey();

} // namespace shadelab::bench
