#pragma once
// The viewer's panes (V, --panes): the window split into columns, one shading mode each, drawn
// from one camera and one light, each with a band of its own above it for its label (its mode,
// its triangles and its frame time), so the label never covers what the pane draws and a pane's
// pixels are `render`'s at the pane's size.
#include <vector>

namespace shadelab::viewer {

// A rectangle of the window in GL's window coordinates: (x, y) its lower-left pixel, y up.
struct WindowRect {
    int x = 0, y = 0, width = 0, height = 0;
};

struct PaneLayout {
    std::vector<WindowRect> scenes; // what each pane draws, left to right
    std::vector<WindowRect> labels; // the band above each
};

// The label band's height for a window `height` pixels high: a line of text a projector at the
// back of a room still shows (a 16th of the window, 20 to 48 pixels).
int labelBandHeight(int height);

// `count` panes side by side in a window of width x height: each width / count wide (the columns
// left over at the right stay background), the band at the top. Empty when the window is too
// small for a pane of at least one pixel.
PaneLayout paneLayout(int width, int height, int count);

} // namespace shadelab::viewer
