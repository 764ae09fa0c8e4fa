#pragma once
// Pixel probes of a drawn page (a chart, a contact sheet): where a colour landed, how many pixels
// a predicate holds for, within a box.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "core/image.h"
#include "plot/page.h"

// In plot's namespace, beside the Page they probe.
namespace shadelab::plot {

inline int channelDistance(Rgba8 a, Rgba8 b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

// The pixel containing a pixel-coordinate position.
inline Rgba8 pixelAt(const Image& image, std::pair<double, double> position) {
    return image.at(static_cast<int>(std::floor(position.first)),
                    static_cast<int>(std::floor(position.second)));
}

inline int countPixels(const Image& image, const PixelBox& box, const auto& predicate) {
    int count = 0;
    for (int y = std::max(0, box.y0); y < std::min(image.height(), box.y1); ++y)
        for (int x = std::max(0, box.x0); x < std::min(image.width(), box.x1); ++x)
            count += predicate(image.at(x, y));
    return count;
}

// The bounding box of the pixels within `colour`'s reach (8 steps), inside `within`.
inline PixelBox boundsOf(const Image& image, Rgba8 colour, const PixelBox& within) {
    PixelBox box{within.x1, within.y1, within.x0, within.y0};
    for (int y = within.y0; y < within.y1; ++y)
        for (int x = within.x0; x < within.x1; ++x)
            if (channelDistance(image.at(x, y), colour) <= 8) {
                box.x0 = std::min(box.x0, x), box.y0 = std::min(box.y0, y);
                box.x1 = std::max(box.x1, x + 1), box.y1 = std::max(box.y1, y + 1);
            }
    return box;
}

} // namespace shadelab::plot
