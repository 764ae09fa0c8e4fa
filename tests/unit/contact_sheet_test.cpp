// The bench's own drawing: the contact sheet's grid and scaling, the progress line and its
// terminal behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "bench/contact_sheet.h"
#include "bench/progress.h"
#include "compare/image_compare.h"
#include "core/error.h"
#include "support/page_probes.h"

namespace shadelab::bench {
// The page, charts and colours of plot/.
using namespace plot;
namespace {

// ---- the contact sheet -------------------------------------------------------------------

Rgba8 cellColour(std::size_t row, std::size_t column, std::size_t image) {
    return {static_cast<std::uint8_t>(40 + 80 * row), static_cast<std::uint8_t>(30 + 60 * column),
            static_cast<std::uint8_t>(image ? 230 : 20), 255};
}

TEST(ContactSheetTest, CellsLandInTheirGridSlots) {
    ContactSheet sheet;
    sheet.title = "sphere";
    sheet.rowHeaders = {"flat", "phong"};
    sheet.columnHeaders = {"8", "32", "128"};
    sheet.imageLabels = {"render", "error"};
    sheet.cells.resize(2);
    for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t c = 0; c < 3; ++c)
            sheet.cells[r].push_back(
                {{Image(64, 48, cellColour(r, c, 0)), Image(64, 48, cellColour(r, c, 1))},
                 "RMSE 3.2"});
    const ContactSheetLayout layout = layoutContactSheet(sheet);
    const Image image = drawContactSheet(sheet);
    ASSERT_EQ(image.width(), layout.width);
    ASSERT_EQ(image.height(), layout.height);
    EXPECT_EQ(layout.slotWidth, 64); // no scaling: the images' own size
    EXPECT_EQ(layout.slotHeight, 48);
    ASSERT_EQ(layout.rows, 2u);
    ASSERT_EQ(layout.columns, 3u);
    ASSERT_EQ(layout.imagesPerCell, 2u);
    for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t c = 0; c < 3; ++c)
            for (std::size_t i = 0; i < 2; ++i) {
                const PixelBox& slot = layout.slot(r, c, i);
                EXPECT_EQ(slot.width(), 64);
                EXPECT_EQ(slot.height(), 48);
                EXPECT_GE(slot.x0, 0);
                EXPECT_LE(slot.x1, image.width());
                const Rgba8 colour = cellColour(r, c, i);
                EXPECT_EQ(countPixels(image, slot, [&](Rgba8 p) { return p == colour; }), 64 * 48)
                    << "row " << r << " column " << c << " image " << i;
                // Only there.
                EXPECT_EQ(countPixels(image, {0, 0, image.width(), image.height()},
                                      [&](Rgba8 p) { return p == colour; }),
                          64 * 48);
                // Columns left to right, rows top to bottom, images of a cell side by side.
                if (i > 0) {
                    EXPECT_GE(slot.x0, layout.slot(r, c, i - 1).x1);
                }
                if (c > 0) {
                    EXPECT_GT(slot.x0, layout.slot(r, c - 1, 1).x1);
                }
                if (r > 0) {
                    EXPECT_GT(slot.y0, layout.slot(r - 1, c, i).y1);
                }
            }
    // The headers and captions are drawn: dark pixels above the first row, left of the first
    // column and under each cell.
    const auto dark = [](Rgba8 p) { return p.r < 128 && p.g < 128 && p.b < 128; };
    const PixelBox& first = layout.slot(0, 0, 0);
    EXPECT_GT(countPixels(image, {first.x0, 0, layout.slot(0, 0, 1).x1, first.y0 - 1}, dark), 30);
    EXPECT_GT(countPixels(image, {0, first.y0, first.x0 - 2, first.y1}, dark), 30);
    EXPECT_GT(
        countPixels(image,
                    {first.x0, first.y1 + 2, layout.slot(0, 0, 1).x1, layout.slot(1, 0, 0).y0 - 1},
                    dark),
        30);
}

TEST(ContactSheetTest, ImagesOfOtherSizesScaleIntoTheCommonSlot) {
    const Rgba8 red{220, 20, 20, 255}, green{20, 200, 40, 255}, blue{30, 40, 210, 255};
    ContactSheet sheet;
    sheet.maxSlotWidth = 100;
    sheet.cells = {{{{Image(200, 100, red)}, ""},
                    {{Image(50, 50, green)}, ""},
                    {{Image(400, 300, blue)}, ""}}};
    const ContactSheetLayout layout = layoutContactSheet(sheet);
    // The largest image, 400x300, scaled down to 100 wide.
    ASSERT_EQ(layout.slotWidth, 100);
    ASSERT_EQ(layout.slotHeight, 75);
    const Image image = drawContactSheet(sheet);
    // 200x100 -> 100x50, centred vertically.
    const PixelBox& s0 = layout.slot(0, 0, 0);
    const PixelBox r = boundsOf(image, red, s0);
    EXPECT_EQ(r.x0, s0.x0);
    EXPECT_EQ(r.x1, s0.x1);
    EXPECT_NEAR(r.y0, s0.y0 + 12, 1);
    EXPECT_NEAR(r.height(), 50, 1);
    // 50x50 -> 75x75 (enlarged), centred horizontally.
    const PixelBox& s1 = layout.slot(0, 1, 0);
    const PixelBox g = boundsOf(image, green, s1);
    EXPECT_NEAR(g.x0, s1.x0 + 12, 1);
    EXPECT_NEAR(g.width(), 75, 1);
    EXPECT_EQ(g.y0, s1.y0);
    EXPECT_EQ(g.y1, s1.y1);
    // 400x300 fills its slot; a solid colour stays that colour through the filter.
    const PixelBox& s2 = layout.slot(0, 2, 0);
    EXPECT_EQ(boundsOf(image, blue, s2).width(), 100);
    EXPECT_LE(channelDistance(image.at((s2.x0 + s2.x1) / 2, (s2.y0 + s2.y1) / 2), blue), 1);
    // Letterbox bars show the slot background.
    EXPECT_EQ(image.at(s0.x0 + 50, s0.y0 + 2), sheet.slotBackground);
}

TEST(ContactSheetTest, TransparentPixelsShowTheSlotBackground) {
    Image render(40, 30, {0, 0, 0, 0});
    for (int y = 10; y < 20; ++y)
        for (int x = 10; x < 30; ++x)
            render.set(x, y, {250, 250, 250, 255});
    ContactSheet sheet;
    sheet.slotBackground = {60, 70, 80, 255};
    sheet.cells = {{{{render, render}, ""}}};
    for (int scaledSlot : {0, 80}) { // the image's own size, then enlarged
        sheet.slotWidth = scaledSlot;
        sheet.slotHeight = scaledSlot * 3 / 4;
        const ContactSheetLayout layout = layoutContactSheet(sheet);
        const Image image = drawContactSheet(sheet);
        const PixelBox& slot = layout.slot(0, 0, 0);
        EXPECT_EQ(image.at(slot.x0 + 1, slot.y0 + 1), sheet.slotBackground);
        EXPECT_LE(channelDistance(image.at((slot.x0 + slot.x1) / 2, (slot.y0 + slot.y1) / 2),
                                  {250, 250, 250, 255}),
                  2);
    }
}

TEST(ContactSheetTest, MissingCellsAndEmptySheetsDrawWithoutThrowing) {
    ContactSheet sheet;
    sheet.title = "nothing yet";
    EXPECT_GE(drawContactSheet(sheet).width(), 200);
    sheet.columnHeaders = {"a", "b"};
    sheet.rowHeaders = {"x", "y"};
    sheet.cells = {{{{Image(20, 20, {255, 0, 0, 255})}, "only one"}}}; // row 1 and column b missing
    const ContactSheetLayout layout = layoutContactSheet(sheet);
    EXPECT_EQ(layout.rows, 2u);
    EXPECT_EQ(layout.columns, 2u);
    const Image image = drawContactSheet(sheet);
    EXPECT_EQ(image.at(layout.slot(1, 1, 0).x0 + 5, layout.slot(1, 1, 0).y0 + 5),
              sheet.slotBackground);
}

TEST(ContactSheetTest, HeatmapKeyColoursAreTheHeatmapsOwn) {
    const std::vector<ColorKeyEntry> key = heatmapKey();
    ASSERT_EQ(key.size(), 5u);
    for (std::size_t i = 0; i < key.size(); ++i)
        for (std::size_t j = i + 1; j < key.size(); ++j)
            EXPECT_GT(channelDistance(key[i].color, key[j].color), 50);
    // A 20-step difference is in the "16+" band.
    const Image a(1, 1, {100, 100, 100, 255}), b(1, 1, {120, 100, 100, 255});
    EXPECT_EQ(differenceHeatmap(a, b).at(0, 0), key[3].color);
    // The key is drawn: its swatches appear under the grid.
    ContactSheet sheet;
    sheet.cells = {{{{Image(30, 30, {0, 0, 0, 255})}, ""}}};
    sheet.keyTitle = "error:";
    sheet.key = key;
    const Image image = drawContactSheet(sheet);
    const PixelBox under{0, layoutContactSheet(sheet).slot(0, 0, 0).y1 + 2, image.width(),
                         image.height()};
    for (const ColorKeyEntry& entry : key)
        EXPECT_GT(countPixels(image, under, [&](Rgba8 p) { return p == entry.color; }), 20)
            << entry.text;
}

// ---- the progress line -------------------------------------------------------------------

TEST(ProgressFormat, BarCountsElapsedAndRemaining) {
    // 12 of 48 in 23 s: 36 more at 23/12 s each is 69 s; 30 cells, 12/48 of them filled.
    EXPECT_EQ(formatProgress(12, 48, 23.0, "sphere:64 phong egl highp 800x600", 120),
              "[#######.......................] 12/48  0:23 elapsed  ~1:09 left  sphere:64 phong "
              "egl highp 800x600");
    EXPECT_EQ(formatProgress(0, 4, 0.0, "first", 120),
              "[..............................] 0/4  0:00 elapsed  ~?:?? left  first");
    EXPECT_EQ(formatProgress(4, 4, 61.4, "", 120),
              "[##############################] 4/4  1:01 elapsed  ~0:00 left");
    EXPECT_EQ(formatProgress(2, 4, 10.0, "x", 120).substr(0, 32),
              "[###############...............]");
}

TEST(ProgressFormat, FitsTheWidthByShrinkingThenCutting) {
    const std::string label = "teapot:32 gouraud osmesa mediump 1920x1080";
    for (int width = 1; width <= 140; ++width) {
        const std::string line = formatProgress(7, 48, 100.0, label, width);
        EXPECT_LE(line.size(), static_cast<std::size_t>(width)) << width;
        EXPECT_EQ(line.find_first_of("\r\n"), std::string::npos);
    }
    // Room for everything at a narrower bar.
    const std::string seventy = formatProgress(7, 48, 100.0, label, 90);
    EXPECT_NE(seventy.find(label), std::string::npos);
    EXPECT_LT(seventy.find(']'), 31u);
    // The label is cut with "...".
    const std::string sixty = formatProgress(7, 48, 100.0, label, 60);
    EXPECT_EQ(sixty.size(), 60u);
    EXPECT_EQ(sixty.substr(sixty.size() - 3), "...");
    // 41 more at 100/7 s each: 586 s.
    EXPECT_EQ(sixty, "[#.........] 7/48  1:40 elapsed  ~9:46 left  teapot:32 go...");
    // Narrower: the label goes, then the elapsed time, then the remaining; bar and counts stay.
    EXPECT_EQ(formatProgress(7, 48, 100.0, label, 45),
              "[#.........] 7/48  1:40 elapsed  ~9:46 left");
    EXPECT_EQ(formatProgress(7, 48, 100.0, label, 35), "[#.........] 7/48  ~9:46 left");
    EXPECT_EQ(formatProgress(7, 48, 100.0, label, 20), "[#.........] 7/48");
    EXPECT_EQ(formatProgress(7, 48, 100.0, label, 8), "[#......");
    EXPECT_EQ(formatProgress(7, 48, 100.0, label, 0), "");
}

TEST(ProgressFormat, OddInputsStayReadable) {
    EXPECT_EQ(formatProgress(9, 4, -5.0, "a\nb", 100),
              "[##############################] 4/4  0:00 elapsed  ~0:00 left  a b");
    EXPECT_EQ(formatProgress(0, 0, NAN, "", 100),
              "[..............................] 0/0  0:00 elapsed  ~?:?? left");
    EXPECT_EQ(formatDuration(5), "0:05");
    EXPECT_EQ(formatDuration(754), "12:34");
    EXPECT_EQ(formatDuration(3723), "1:02:03");
    EXPECT_EQ(formatDuration(-1), "?:??");
    EXPECT_EQ(formatDuration(INFINITY), "?:??");
}

TEST(ProgressBarTest, WritesNothingWhenNotATerminal) {
    std::FILE* file = std::tmpfile();
    ASSERT_NE(file, nullptr);
    {
        ProgressBar bar(true, file);
        EXPECT_FALSE(bar.active());
        bar.update(1, 3, "sphere:8");
        bar.update(3, 3, "done");
        bar.finish();
    }
    EXPECT_EQ(std::ftell(file), 0L);
    std::fclose(file);
}

TEST(ProgressBarTest, RedrawsInPlaceOnATerminalAndClearsTheLine) {
    const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
        GTEST_SKIP() << "no pseudo-terminal";
    const char* name = ::ptsname(master);
    ASSERT_NE(name, nullptr);
    std::FILE* terminal = std::fopen(name, "w");
    ASSERT_NE(terminal, nullptr);
    winsize size{};
    size.ws_col = 50;
    size.ws_row = 24;
    ASSERT_EQ(::ioctl(::fileno(terminal), TIOCSWINSZ, &size), 0);
    EXPECT_EQ(terminalColumns(::fileno(terminal)), 50);
    {
        ProgressBar bar(true, terminal);
        EXPECT_TRUE(bar.active());
        bar.update(1, 4, "sphere:8 flat egl highp 320x240 and a long tail");
        bar.update(2, 4, "b");
        bar.finish();
    }
    std::fclose(terminal);
    std::string written;
    char buffer[4096];
    pollfd ready{master, POLLIN, 0};
    while (::poll(&ready, 1, 200) > 0 && (ready.revents & POLLIN)) {
        const ssize_t n = ::read(master, buffer, sizeof buffer);
        if (n <= 0) break;
        written.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(master);
    EXPECT_EQ(written.find('\n'), std::string::npos);
    EXPECT_NE(written.find("1/4"), std::string::npos);
    EXPECT_NE(written.find("2/4"), std::string::npos);
    // Every redraw starts with '\r' and fits 49 columns; the last one blanks the line.
    ASSERT_FALSE(written.empty());
    EXPECT_EQ(written.front(), '\r');
    std::size_t start = 0;
    std::string last;
    while (start < written.size()) {
        const std::size_t end = std::min(written.find('\r', start + 1), written.size());
        last = written.substr(start + 1, end - start - 1);
        EXPECT_LE(last.size(), 49u) << last;
        start = end;
    }
    EXPECT_EQ(written.back(), '\r');
    const std::size_t blankStart = written.rfind('\r', written.size() - 2);
    const std::string blank = written.substr(blankStart + 1, written.size() - blankStart - 2);
    EXPECT_FALSE(blank.empty());
    EXPECT_EQ(blank.find_first_not_of(' '), std::string::npos) << blank;
}

} // namespace
} // namespace shadelab::bench
