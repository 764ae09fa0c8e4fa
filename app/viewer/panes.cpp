#include "viewer/panes.h"

#include <algorithm>

namespace shadelab::viewer {

int labelBandHeight(int height) { return std::clamp(height / 16, 20, 48); }

PaneLayout paneLayout(int width, int height, int count) {
    PaneLayout layout;
    const int band = labelBandHeight(height);
    const int paneWidth = count > 0 ? width / count : 0;
    if (paneWidth < 1 || height - band < 1) return layout;
    for (int i = 0; i < count; ++i) {
        layout.scenes.push_back({i * paneWidth, 0, paneWidth, height - band});
        layout.labels.push_back({i * paneWidth, height - band, paneWidth, band});
    }
    return layout;
}

} // namespace shadelab::viewer
